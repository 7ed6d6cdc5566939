"""How the numba kernels' helper functions compile.

numba counts references to every array a compiled function receives: it increments the count of
each array argument on entry and decrements it on return, with atomic instructions, and its
pruning pass leaves them in functions with loops and branches. A helper that takes a dozen arrays
and runs for every wheel at every step pays for these more than for its arithmetic: in the 3D
crossing the counting took half the CPU time (`benchmarks/ttbi_one_path.py`, before and after).
A helper that allocates no array needs no counting: `_nrt=False` compiles it without numba's
runtime, and numba refuses to compile such a function if it allocates (a typing error at its
first compilation, never a wrong result). The caller keeps every array alive for the call.
"""

from __future__ import annotations

import numba

#: A helper called only from compiled kernels: no Python or C entry point (each costs compile
#: time: eurocheck/solver/_modal_kernels.py measured about 0.5 s apiece) and no reference counting.
callee = numba.njit(no_cpython_wrapper=True, no_cfunc_wrapper=True, _nrt=False)

#: A helper that tests also call from Python: cached, with its entry point, no reference counting.
callable_callee = numba.njit(cache=True, _nrt=False)
