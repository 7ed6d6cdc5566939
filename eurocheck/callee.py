"""How the numba kernels' helper functions compile.

numba counts references to every array a compiled function receives: it increments the count of
each array argument on entry and decrements it on return, with atomic instructions, and its
pruning pass leaves them in functions with loops and branches. A helper that takes a dozen arrays
and runs for every wheel at every step pays for these more than for some of its arithmetic: in
the vertical-plane crossing through the 3D kernel on rigid rails (HSLM-A3, 46 wheelsets, over the
D5.1 25 m bridge at 390 km/h; measured with benchmarks/ttbi_one_path.py, since removed: that
crossing is now `simulate.crossing` itself) they took 35 % of the CPU time (1.77 -> 1.15 s, the
same bits).

`_nrt=False` compiles a helper without numba's runtime, so without that counting. It is a
private numba option (numba uses it for its own sort and string helpers); tests/test_callee.py
checks that it still takes effect. Two rules make it safe, because the caller keeps every array
alive for the call: such a helper allocates no array (numba refuses to compile one that does: a
typing error at its first compilation) and returns no array, not even an argument (numba would
compile that, and the caller's counts would go wrong). Every helper here returns scalars.

numba's cache checks a cached kernel against its own file only; eurocheck.kernel_cache removes
the cached kernels when any file of compiled code (this one included) has changed.
"""

from __future__ import annotations

import numba

#: A helper called only from compiled kernels: no Python or C entry point (each costs compile
#: time: eurocheck/solver/_modal_kernels.py measured about 0.5 s apiece) and no reference counting.
callee = numba.njit(no_cpython_wrapper=True, no_cfunc_wrapper=True, _nrt=False)

#: A helper that tests also call from Python: cached, with its entry point, no reference counting.
callable_callee = numba.njit(cache=True, _nrt=False)

#: A callee inlined into each caller in numba's IR, for a helper called per wheel with a long
#: argument list (LLVM leaves a large helper a call, its arrays passed and reloaded at every
#: call). `_kernel3d._wheel_contact` and `_creep` so inlined, against both plain callees, in one
#: process, the runs interleaved (5 each, least and median CPU time), the same bits:
#: the vertical-plane crossing above (flat treads, no creep) 0.68 and
#: 0.73 s -> 0.51 and 0.53 s; a crossing of examples/d51-slab-25m-3d (cone, creep) 2.32 and
#: 3.85 s -> 2.07 and 2.62 s. numba inlines only calls of at most 30 arguments (CPython passes
#: more as *args, which numba cannot inline).
inlined_callee = numba.njit(inline="always", no_cpython_wrapper=True, no_cfunc_wrapper=True, _nrt=False)
