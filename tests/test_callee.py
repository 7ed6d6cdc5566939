"""eurocheck.callee: kernel helpers compiled without numba's reference counting (the private
option `_nrt=False`, which numba could change without notice): these tests fail if it stops
taking effect or stops refusing allocation."""

import numba
import numpy as np
import pytest
from numba import types

from eurocheck.callee import callee
from eurocheck.ttbi import _kernel3d


def test_the_wheel_contact_compiles_without_reference_counts():
    """The 3D kernel's per-wheel contact (`_kernel3d._wheel_contact`, ten array arguments),
    compiled on its own for the kernel's argument types: as a plain numba callee (entry points
    off, the runtime on) its code increments the count of its arrays (10 NRT_incref calls, the
    atomic counting eurocheck/callee.py measures); as `callee` it holds none."""
    f64, a1, a2, a3 = types.float64, types.float64[::1], types.float64[:, ::1], types.float64[:, :, ::1]
    signature = (types.int64,) + (f64,) * 13 + (a3, a3, a3, f64, f64) + (a2,) * 6 + (f64, f64, a1)
    counts = {}
    for name, decorator in (("plain", numba.njit(no_cpython_wrapper=True, no_cfunc_wrapper=True)), ("callee", callee)):
        helper = decorator(_kernel3d._wheel_contact.py_func)
        helper.compile(signature)
        counts[name] = helper.inspect_llvm(signature).count("call void @NRT_incref")
    assert counts["plain"] > 0
    assert counts["callee"] == 0


def test_a_callee_that_allocates_is_refused_at_compilation():
    """numba refuses to compile an allocating function without its runtime (a typing error), so a
    helper that breaks callee.py's first rule fails loudly, never silently."""

    @callee
    def allocates(n):
        return np.zeros(n).sum()

    @numba.njit
    def kernel(n):
        return allocates(n)

    with pytest.raises(numba.core.errors.TypingError):
        kernel(3)
