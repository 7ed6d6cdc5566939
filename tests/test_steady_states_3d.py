"""The solver of the 3D model's static and steady states (eurocheck.ttbi.states3d): the contact
of every wheelset at rest in one compiled call (contacts_at_rest, _kernel3d.contact_forces_at_rest)
against the kernel's own contact of each wheel, and the Newton on every DOF (wheelset_newton)
against the per-wheelset Newton it replaced, to the last bit; a residual it cannot lower is
refused. The vehicle: test_curving_3d's HSLM-A1 power car on S1002 / 60E1."""

import numba
import numpy as np
import pytest
import scipy.sparse
import scipy.sparse.linalg

from eurocheck.ttbi import _kernel3d
from test_curving_3d import power_car  # noqa: F401 (the fixture)


def test_the_wheelset_newton_reports_a_residual_it_cannot_lower():
    """states3d.wheelset_newton, the solver of the steady states (on rigid rails and on the
    two-rail track): a smooth problem converges to its solution; one whose wheelset force jumps
    (no root: sign(y) times 10 N against a 1 N/m spring and a 1 N load) raises instead of
    returning a point whose residual is not small: a converged state needs both a vanishing step
    and a residual below states3d.NEWTON_RESIDUAL x |loads|)."""
    from types import SimpleNamespace

    from eurocheck.ttbi.errors3d import TTBI3DError
    from eurocheck.ttbi.states3d import wheelset_newton

    vehicle = SimpleNamespace(stiffness=scipy.sparse.identity(2, format="csr"), wheelset_dofs=np.array([[0, 1, -1, -1]]))
    loads = np.array([1.0, 2.0])
    smooth = wheelset_newton(vehicle, loads, np.zeros(2), lambda Q: np.array([[-q[0], -3.0 * q[1], 0.0, 0.0] for q in Q]), 30, 1e-12, "smooth")
    np.testing.assert_allclose(smooth, [0.5, 0.5], rtol=1e-12)
    with pytest.raises(TTBI3DError, match="jump"):
        wheelset_newton(vehicle, loads, np.zeros(2), lambda Q: np.array([[-10.0 * np.sign(q[0] - 0.3), 0.0, 0.0, 0.0] for q in Q]), 30, 1e-12, "jump")


@numba.njit
def _one_wheel(i, s, r0, speed, q, z_rail, y_rail, c_e, c_gamma, c_radius, y0, dy, c_h, c_h23, k11, k22, k23, k33, mu, curvature, out):
    """The kernel's contact of one wheel at rest, called from Python (the kernel's callee has no
    Python entry point)."""
    _kernel3d._wheel_contact(i, s, r0, speed, q[1], q[0], q[2], 0.0, 0.0, q[3], 0.0, z_rail, y_rail, 0.0, c_e, c_gamma, c_radius, y0, dy, c_h, c_h23,
                             k11, k22, k23, k33, mu, curvature, out)  # fmt: skip


def test_the_contacts_at_rest_of_every_wheelset_in_one_call(power_car):
    """states3d.contacts_at_rest (_kernel3d.contact_forces_at_rest, the static and steady states'
    contact, every wheelset in one compiled call): each wheel side's (F_y, F_z, M_roll, M_yaw)
    equals, to the last bit, the kernel's own contact of that wheel at rest (_wheel_contact: left
    at -b0, right at +b0), with creep at 300 km/h, on a 1000 m curve, on displaced rails, for
    offsets that put the outer wheelsets on a flange (+-9 mm on S1002/60E1: the flange point in
    contact) and the inner ones on the tread."""
    from eurocheck.ttbi.states3d import contacts_at_rest

    _, vehicle, contact, _ = power_car
    n = vehicle.wheelset_dofs.shape[0]
    rng = np.random.default_rng(5)
    Q = np.column_stack([np.linspace(-9e-3, 9e-3, n), 1e-4 + 1e-5 * rng.random(n), 1e-3 * rng.standard_normal(n), 1e-3 * rng.standard_normal(n)])
    rails = 1e-4 * rng.standard_normal((n, 4))
    sides = contacts_at_rest(vehicle, contact, Q, speed=300 / 3.6, curvature=1e-3, rails=rails)
    c, work, flanges = contact, np.zeros(6), []
    for j in range(n):
        for side in range(2):
            _one_wheel(side, (-1.0 if side == 0 else 1.0) * vehicle.b0[j], vehicle.r0[j], 300 / 3.6, Q[j], rails[j, side], rails[j, 2 + side],
                       c.e, c.gamma, c.radius, c.y0, c.dy, c.c_h, c.c_h ** (2 / 3), c.k11, c.k22, c.k23, c.k33, c.mu, 1e-3, work)  # fmt: skip
            assert np.array_equal(sides[j, side], work[:4])
            flanges.append(work[4])
    assert flanges[0] == 1.0 and flanges[-1] == 1.0 and sum(flanges) == 2.0  # the outer wheelsets' leading flanges, no other


def _newton_per_wheelset(vehicle, loads, u, force, iterations=30, tolerance=1e-12):
    """states3d.wheelset_newton as it was before it took every wheelset at once (force(j, q_j)
    per wheelset, the Jacobian assembled entry by entry): the reference of the test below."""
    K = vehicle.stiffness.tocsr()
    dofs = vehicle.wheelset_dofs
    present = [np.flatnonzero(row >= 0) for row in dofs]
    values = lambda x, j: np.where(dofs[j] >= 0, x[np.maximum(dofs[j], 0)], 0.0)  # noqa: E731

    def residual(x):
        r = loads - K @ x
        for j, row in enumerate(dofs):
            r[row[present[j]]] += force(j, values(x, j))[present[j]]
        return r

    r = residual(np.array(u, dtype=float))
    for _ in range(iterations):
        rows, cols, entries = [], [], []
        for j, row in enumerate(dofs):
            for a in present[j]:
                dq = np.zeros(4)
                dq[a] = 1e-8
                column = (force(j, values(u, j) + dq) - force(j, values(u, j) - dq)) / 2e-8
                rows += [row[b] for b in present[j]]
                cols += [row[a]] * present[j].size
                entries += [column[b] for b in present[j]]
        step = scipy.sparse.linalg.spsolve((scipy.sparse.csr_matrix((entries, (rows, cols)), shape=K.shape) - K).tocsc(), -r)
        for _ in range(12):
            if np.linalg.norm(residual(u + step)) <= np.linalg.norm(r):
                break
            step *= 0.5
        u, r = u + step, residual(u + step)
        if np.max(np.abs(step)) < tolerance:
            return u
    raise AssertionError("the reference did not converge")


def test_the_wheelset_newton_takes_every_wheelset_at_once_with_the_same_bits():
    """states3d.wheelset_newton (every wheelset's force in one call, the Jacobian by index arrays)
    gives, to the last bit, the solution of the per-wheelset Newton it replaced, on three
    wheelsets of which two lack DOFs (-1: no yaw; no roll and no yaw) under a smooth stiffening
    contact, coupled through a spring matrix."""
    from types import SimpleNamespace

    from eurocheck.ttbi.states3d import wheelset_newton

    dofs = np.array([[0, 1, 2, 3], [4, 5, 6, -1], [7, 8, -1, -1]])
    K = scipy.sparse.diags([np.full(9, 4e6), np.full(8, -1e6), np.full(8, -1e6)], [0, 1, -1], format="csr")
    vehicle = SimpleNamespace(stiffness=K, wheelset_dofs=dofs)
    gains = np.array([2e6, 3e6, 1e5, 5e4])

    def force(j, q):
        return -gains * (1 + j) * (q + 50.0 * q**3)

    loads = np.linspace(1e3, 9e3, 9)
    expected = _newton_per_wheelset(vehicle, loads, np.zeros(9), force)
    found = wheelset_newton(vehicle, loads, np.zeros(9), lambda Q: np.array([force(j, q) for j, q in enumerate(Q)]), 30, 1e-12, "test")
    assert np.array_equal(found, expected)
    assert np.abs(found).max() > 1e-3  # the cubic term matters (Newton iterated)
