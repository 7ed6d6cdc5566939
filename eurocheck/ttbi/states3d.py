"""The 3D vehicle's states at rest on its contact, where the crossings start (`crossing3d`, and on
the two-rail track `track3d`): on level, straight rails (`static_state_3d`: wheelsets seated by
Newton on their bounce and roll, the suspensions in equilibrium) and on a constant curve with
cant in its track-following frame (`curve_loads`, the constant forces that replace gravity;
`steady_curving_state`, every DOF by `wheelset_newton`, with a continuation from straight track
where Newton alone finds none, and settling in time where the continuation stalls). Equations
and their sources: docs/vehicles-3d.md, "Steady curving".
"""

from __future__ import annotations

import dataclasses
import math
import warnings
from typing import TYPE_CHECKING

import numpy as np
import scipy.sparse
import scipy.sparse.linalg

from eurocheck.ttbi import _kernel3d
from eurocheck.ttbi.errors3d import CrossingNotCompleted, TTBI3DError

if TYPE_CHECKING:
    from eurocheck.ttbi.crossing3d import ContactTables, Curve, Vehicle3D

#: A seated wheelset's Newton step, and the static state's last change, below this [m, rad].
NEWTON_TOLERANCE = 1e-13


def contacts_at_rest(vehicle: Vehicle3D, contact: ContactTables, Q: np.ndarray, wheelsets=slice(None), speed: float = 1.0, curvature: float = 0.0,
                     rails: np.ndarray | None = None, creep: bool = True) -> np.ndarray:  # fmt: skip
    """(n, 2, 4): (F_y, F_z, M_roll, M_yaw) of each wheel side (left, right) on the wheelsets
    `wheelsets` at rest, Q (n, 4) their (y, z, roll, yaw) [m, rad] (`wheelset_values`): every
    velocity zero, the creep forces as at `speed` [m/s] (none without `creep`), on `rails` (n, 4:
    z left, z right, y left, y right [m]; None: level, undisplaced) [N, N m]. One compiled call
    (_kernel3d.contact_forces_at_rest) for all of them."""
    c = contact
    k = (c.k11, c.k22, c.k23, c.k33) if creep else (np.zeros_like(c.k11),) * 4
    Q = np.ascontiguousarray(np.atleast_2d(Q), dtype=float)
    out = np.zeros((Q.shape[0], 2, 4))
    rails = np.zeros((Q.shape[0], 4)) if rails is None else np.ascontiguousarray(rails, dtype=float)
    b0, r0 = np.ascontiguousarray(np.atleast_1d(vehicle.b0[wheelsets]), dtype=float), np.ascontiguousarray(np.atleast_1d(vehicle.r0[wheelsets]), dtype=float)
    _kernel3d.contact_forces_at_rest(Q, rails, float(speed), b0, r0, c.e, c.gamma, c.radius, c.y0, c.dy, c.c_h, c.c_h ** (2 / 3),
                                     *k, c.mu if creep else 0.0, curvature, out)  # fmt: skip
    return out


def wheelset_values(vehicle: Vehicle3D, u: np.ndarray) -> np.ndarray:
    """(n_wheelsets, 4): each wheelset's (y, z, roll, yaw) in the state u, 0 where it lacks the freedom."""
    dofs = vehicle.wheelset_dofs
    return np.where(dofs >= 0, u[np.maximum(dofs, 0)], 0.0)


def _wheelset_forces(contact: ContactTables, j: int, vehicle: Vehicle3D, z: float, phi: float) -> np.ndarray:
    """Contact force on the wheelset's (z, roll) and the two wheel loads at rest on level rails (no creep)."""
    sides = contacts_at_rest(vehicle, contact, np.array([[0.0, z, phi, 0.0]]), slice(j, j + 1), creep=False)[0]
    return np.array([sides[0, 1] + sides[1, 1], sides[0, 2] + sides[1, 2], -sides[0, 1], -sides[1, 1]])


def _first_guess(contact: ContactTables, load: float) -> float:
    """The bounce that gives each of two tread contacts half the load [m] (Newton's start)."""
    return float((max(load, 1.0) / (2.0 * np.max(contact.c_h[:, 0]))) ** (2.0 / 3.0))


def _seat_wheelset(contact, j, vehicle, load, moment, z, phi):
    """Newton on (z, roll) of wheelset j (roll only where it is a DOF) so that the contact carries
    the suspension's and gravity's `load` [N] and roll `moment` [N m]."""
    has_roll = vehicle.wheelset_dofs[j, 2] >= 0
    for _ in range(100):
        f = _wheelset_forces(contact, j, vehicle, z, phi)
        residual = np.array([load + f[0], moment + f[1]])[: 2 if has_roll else 1]
        h = 1e-9
        columns = [(_wheelset_forces(contact, j, vehicle, z + h, phi)[:2] - f[:2]) / h]
        if has_roll:
            columns.append((_wheelset_forces(contact, j, vehicle, z, phi + h)[:2] - f[:2]) / h)
        J = np.array(columns).T[: residual.size]
        step = np.linalg.solve(J, -residual)
        z += step[0]
        phi += step[1] if has_roll else 0.0
        if np.max(np.abs(step)) < NEWTON_TOLERANCE:
            return z, phi
    raise TTBI3DError(f"wheelset {j}: no static contact equilibrium found (check the loads and the Hertz constants)")


def static_state_3d(vehicle: Vehicle3D, contact: ContactTables) -> np.ndarray:
    """The vehicle at rest on level, straight rails: wheelsets centred (y = yaw = 0), their bounce
    and roll seated on the contact, every other DOF in equilibrium with the suspensions [m, rad].
    A lateral force at rest (an asymmetric vehicle) is not balanced: the run starts from it."""
    K = vehicle.stiffness.tocsr()
    seated = vehicle.wheelset_dofs[:, 1:3]
    held = np.unique(vehicle.wheelset_dofs[vehicle.wheelset_dofs >= 0])
    free = np.setdiff1d(np.arange(vehicle.mass.size), held)
    solve = scipy.sparse.linalg.factorized(K[free][:, free].tocsc()) if free.size else None
    u = np.zeros(vehicle.mass.size)
    z = np.zeros(seated.shape[0])
    phi = np.zeros(seated.shape[0])
    for _ in range(50):
        if solve is not None:
            u[free] = solve(vehicle.gravity[free] - K[free][:, held] @ u[held])
        reaction = vehicle.gravity - K @ u
        previous = u[held].copy()
        for j, (dz, droll) in enumerate(seated):
            moment = reaction[droll] if droll >= 0 else 0.0
            z[j], phi[j] = _seat_wheelset(contact, j, vehicle, reaction[dz], moment, z[j] if z[j] else _first_guess(contact, reaction[dz]), phi[j])
            u[dz] = z[j]
            if droll >= 0:
                u[droll] = phi[j]
        if np.max(np.abs(u[held] - previous)) < NEWTON_TOLERANCE:
            return u
    raise TTBI3DError("no static equilibrium of the vehicle found")


def static_state_on_rails(vehicle: Vehicle3D) -> tuple[np.ndarray, np.ndarray]:
    """Rigid contact: the vehicle at rest with every wheelset on level rails (z = 0; no lateral,
    roll or yaw DOF), the other DOFs in equilibrium with the suspensions [m, rad], and the static
    load of each wheel, half its wheelset's reaction [N] (left, right of each wheelset)."""
    K = vehicle.stiffness.tocsr()
    held = vehicle.wheelset_dofs[:, 1]
    free = np.setdiff1d(np.arange(vehicle.mass.size), held)
    u = np.zeros(vehicle.mass.size)
    if free.size:
        u[free] = scipy.sparse.linalg.spsolve(K[free][:, free].tocsc(), vehicle.gravity[free])
    reaction = vehicle.gravity - K @ u
    return u, np.repeat(0.5 * reaction[held], 2)


def _steady_contacts(vehicle: Vehicle3D, contact: ContactTables, curvature: float):
    """The function Q -> contact forces on every wheelset's (y, z, roll, yaw) at rest in the
    track-following frame (every velocity zero, rails undisplaced), Q (n_wheelsets, 4) their DOF
    values: the creepages are then those of the geometry alone (kernel docstring), whatever the
    speed."""

    def forces(Q: np.ndarray) -> np.ndarray:
        sides = contacts_at_rest(vehicle, contact, Q, curvature=curvature)
        return sides[:, 0] + sides[:, 1]

    return forces


def steady_curving_state(vehicle: Vehicle3D, contact: ContactTables, loads: np.ndarray, curvature: float, u: np.ndarray,
                         iterations: int = 30, tolerance: float = 1e-12) -> np.ndarray:  # fmt: skip
    """The vehicle at rest in the curve's track-following frame [m, rad]: loads - K u + contact(u)
    = 0 on every DOF, with the contact's creep forces at zero velocities (steady curving: every
    body moves with its frame), by `wheelset_newton` from u (the static state under `loads`,
    wheelsets centred). tolerance: on the largest step [m, rad]."""
    return wheelset_newton(
        vehicle, loads, u, _steady_contacts(vehicle, contact, curvature), iterations, tolerance,
        f"no steady curving state found (curve radius {1 / curvature:.5g} m): check the curve, the cant and the contact tables' range" if curvature else "no steady state found",
    )


#: A Newton solution's residual must be below this fraction of the loads' norm (besides its last step
#: being below the tolerance): a step that merely stopped moving is not a solution.
NEWTON_RESIDUAL = 1e-8


def wheelset_newton(vehicle: Vehicle3D, loads: np.ndarray, u: np.ndarray, wheelset_forces, iterations: int, tolerance: float, failure: str) -> np.ndarray:
    """Newton on every DOF of loads - K u + sum_j F_j(q_j) = 0, F_j the contact force on wheelset
    j's (y, z, roll, yaw) q_j, F = wheelset_forces(Q) for every wheelset at once (Q, F: (n_wheelsets,
    4); F_j depends on q_j alone): the Jacobian -K plus each wheelset's 4 x 4 derivatives by central
    differences (every wheelset's column a from one pair of calls), the step halved (up to 12
    times) while the residual grows.
    Converged when the last step is below `tolerance` [m, rad] and the residual below
    NEWTON_RESIDUAL x |loads|; a step that no halving makes lower the residual, a singular
    Jacobian (a wheel off its rail) or `iterations` without convergence raise TTBI3DError(failure)."""
    K = vehicle.stiffness.tocsr()
    dofs = vehicle.wheelset_dofs
    u = np.array(u, dtype=float)
    small = NEWTON_RESIDUAL * max(float(np.linalg.norm(loads)), 1.0)
    wheelset, freedom = np.nonzero(dofs >= 0)  # every wheelset DOF, wheelset by wheelset
    targets = dofs[wheelset, freedom]
    # the Jacobian's entries d F_j[b] / d q_j[a]: wheelset j, column a, row b over the DOFs present
    entry = np.array([(j, a, b) for j in range(dofs.shape[0]) for a in np.flatnonzero(dofs[j] >= 0) for b in np.flatnonzero(dofs[j] >= 0)], dtype=np.int64).reshape(-1, 3)
    entry_rows, entry_cols = dofs[entry[:, 0], entry[:, 2]], dofs[entry[:, 0], entry[:, 1]]

    def values(x):
        return wheelset_values(vehicle, x)

    def residual(x):
        r = loads - K @ x
        np.add.at(r, targets, wheelset_forces(values(x))[wheelset, freedom])  # (add.at: a DOF two wheelsets shared would take both)
        return r

    r = residual(u)
    for _ in range(iterations):
        Q = values(u)
        columns = np.zeros((4,) + Q.shape)
        for a in range(4):
            dQ = np.zeros_like(Q)
            dQ[:, a] = 1e-8
            columns[a] = (wheelset_forces(Q + dQ) - wheelset_forces(Q - dQ)) / 2e-8
        entries = columns[entry[:, 1], entry[:, 0], entry[:, 2]]
        D = scipy.sparse.csr_matrix((entries, (entry_rows, entry_cols)), shape=K.shape)
        with warnings.catch_warnings():  # a singular Jacobian (a wheel off its rail) gives NaN: refused below
            warnings.simplefilter("ignore", scipy.sparse.linalg.MatrixRankWarning)
            step = scipy.sparse.linalg.spsolve((D - K).tocsc(), -r)
        if not np.all(np.isfinite(step)):
            raise TTBI3DError(f"{failure}: the Jacobian is singular (a wheel off its rail, or a DOF without any stiffness)")
        for _ in range(12):
            trial = u + step
            r_trial = residual(trial)
            if np.linalg.norm(r_trial) <= np.linalg.norm(r):
                break
            step *= 0.5
        else:
            if np.linalg.norm(r) <= small:  # already converged: the residual is at round-off
                return u
            raise TTBI3DError(f"{failure}: no step along Newton's direction lowers the residual ({np.linalg.norm(r):.3g} N)")
        u, r = trial, r_trial
        if np.max(np.abs(step)) < tolerance and np.linalg.norm(r) <= small:
            return u
    raise TTBI3DError(failure)


class _ContinuationStalled(TTBI3DError):
    """The continuation's last solution `state` at `fraction` of the curve's loads."""

    def __init__(self, message: str, state: np.ndarray, fraction: float):
        super().__init__(message)
        self.state, self.fraction = state, fraction


def continuation(solve, u: np.ndarray, stalled) -> np.ndarray:
    """solve(1, .) by continuation: solve(t, u) for t from 0 (where u is the solution) to 1, each
    from the last solution; the step in t grows by 1.5 after a success and halves after a failure
    (TTBI3DError, LinAlgError), down to 1/256: then _ContinuationStalled(stalled(t, failure)) with
    the last solution and its t."""
    t, step = 0.0, 0.25
    while t < 1.0:
        trial = min(1.0, t + step)
        try:
            u = solve(trial, u)
            t, step = trial, 1.5 * step
        except (TTBI3DError, np.linalg.LinAlgError) as exc:
            step *= 0.5
            if step < 1.0 / 256.0:
                raise _ContinuationStalled(stalled(t, exc), u, t) from exc
    return u


def _continued_curving_state(vehicle: Vehicle3D, contact: ContactTables, loads: np.ndarray, curvature: float) -> np.ndarray:
    """steady_curving_state by continuation from the straight track's static state: the curve's
    loads and curvature scaled by t from 0 to 1 (a sharp curve, where the flanges close, is out of
    Newton's reach from centred wheelsets)."""
    return continuation(
        lambda t, u: steady_curving_state(vehicle, contact, vehicle.gravity + t * (loads - vehicle.gravity), t * curvature, u),
        static_state_3d(vehicle, contact),
        lambda t, exc: f"no steady curving state found: the continuation from straight track stalled at {100 * t:.0f} % of the curve's loads",
    )


#: Settling in time where the continuation stalls: chunks of this many seconds [s], at most
#: SETTLE_CHUNKS of them, each followed by a Newton polish.
SETTLE_CHUNK = 2.0
SETTLE_CHUNKS = 4


def _settled_curving_state(vehicle: Vehicle3D, contact: ContactTables, loads: np.ndarray, curve: Curve, speed: float, stall: _ContinuationStalled) -> np.ndarray:
    """steady_curving_state where the continuation stalls (wheelsets running into their flanges,
    whose steep contact forces leave Newton without a descent direction near the solution): the
    vehicle runs under the whole curve's loads on rigid rails from the continuation's last
    solution, by the crossing's own kernel, for SETTLE_CHUNK seconds; Newton then polishes the
    state it reached (its basin contains the solution once the suspension's transient has
    decayed); if it fails, another chunk from that state, started at rest (the kernel returns
    displacements only), up to SETTLE_CHUNKS. The result is Newton's solution, as without the
    fallback."""
    from eurocheck.ttbi.crossing3d import Bridge3D, crossing3d

    nowhere = Bridge3D(np.ones(1), np.zeros(1), np.array([0.0, 1.0]), np.zeros((4, 1, 4, 1)), 1.0, False)  # every shape zero: rigid ground
    u = stall.state
    for _ in range(SETTLE_CHUNKS):
        try:
            run = crossing3d(nowhere, vehicle, contact, speed, [], approach=speed * SETTLE_CHUNKS * SETTLE_CHUNK, duration=SETTLE_CHUNK, curve=curve, initial_state=(u, np.zeros_like(u)))
        except TTBI3DError as exc:  # (a wheel off its rail under loads the vehicle cannot carry)
            raise TTBI3DError(f"{stall}; settling in time from there failed: {exc}") from exc
        u = run.final_state
        try:
            return steady_curving_state(vehicle, contact, loads, curve.curvature, u)
        except (TTBI3DError, np.linalg.LinAlgError):
            continue
    raise TTBI3DError(f"{stall}; settling in time from there for {SETTLE_CHUNKS * SETTLE_CHUNK:g} s reached no state Newton could polish")


def curving_start(vehicle: Vehicle3D, contact: ContactTables, loads: np.ndarray, curve: Curve, speed: float) -> np.ndarray:
    """The steady curving state the crossing starts from: Newton from the wheelsets seated under
    the curve's loads, else the continuation from straight track, else (where the continuation
    stalls) settling in time from its last solution. Where there is none (a wheel lifts off under
    the unbalanced force, or the wheelsets find no equilibrium within the contact), the vehicle
    cannot run this curve at this speed in the model: CrossingNotCompleted, so that a sweep
    records the speed instead of stopping."""
    failures = (TTBI3DError, np.linalg.LinAlgError)
    try:
        try:
            seated = static_state_3d(dataclasses.replace(vehicle, gravity=loads), contact)
            return steady_curving_state(vehicle, contact, loads, curve.curvature, seated)
        except failures:
            try:
                return _continued_curving_state(vehicle, contact, loads, curve.curvature)
            except _ContinuationStalled as stall:
                return _settled_curving_state(vehicle, contact, loads, curve, speed, stall)
    except failures as exc:
        raise CrossingNotCompleted(
            f"no steady curving state at {3.6 * speed:.0f} km/h on the {abs(curve.radius):g} m curve with cant {1e3 * curve.cant:g} mm "
            f"(a wheel lifting off under the unbalanced force, or no wheelset equilibrium within the contact tables): {exc}"
        ) from exc


def static_wheel_loads(vehicle: Vehicle3D, contact: ContactTables, u: np.ndarray) -> np.ndarray:
    """Q per wheel (left, right of each wheelset) in the state u at rest [N]."""
    dofs = vehicle.wheelset_dofs
    loads = [_wheelset_forces(contact, j, vehicle, u[dofs[j, 1]], u[dofs[j, 2]] if dofs[j, 2] >= 0 else 0.0)[2:] for j in range(dofs.shape[0])]
    return np.concatenate(loads)


def curve_loads(vehicle: Vehicle3D, curve: Curve, speed: float) -> np.ndarray:
    """The constant generalised forces on the vehicle's DOFs in the curve's track-following frame
    [N, N m] (they replace `gravity`): per body of mass m, weight m g and the centrifugal force
    m v^2 / R resolved on the canted track plane,
        lateral (y, in the track plane, right positive)  m (g sin phi_t - (v^2 / R) cos phi_t),
        normal (z, down positive)                        m (g cos phi_t + (v^2 / R) sin phi_t),
    both at its centre of gravity (the DOFs' reference point: no roll moment), plus the
    suspensions' force of the curved frames, curve_force / R. Exact in the cant angle: sin phi_t =
    cant / s by the definition of the cant. g m is the body's weight in `gravity`."""
    if vehicle.body_dofs is None or vehicle.curve_force is None:
        raise TTBI3DError("a curved track needs the vehicle's bodies (Vehicle3D.body_dofs and curve_force, from vehicles_3d.crossing_inputs)")
    if np.ptp(vehicle.b0) > 1e-12:
        raise TTBI3DError("a curved track needs one rail-centre distance 2 b0 for every wheelset")
    phi = curve.cant_angle(float(vehicle.b0[0]))
    centripetal = speed**2 * curve.curvature  # [m/s2], signed as the curvature
    load = np.array(vehicle.gravity, dtype=float)
    for y, z in vehicle.body_dofs:
        weight, mass = vehicle.gravity[z], vehicle.mass[z]
        if y < 0 and mass > 0.0:
            raise TTBI3DError("a curved track needs every body free to sway: a body without a lateral DOF could not carry its centrifugal force")
        load[z] = weight * math.cos(phi) + mass * centripetal * math.sin(phi)
        load[y] += weight * math.sin(phi) - mass * centripetal * math.cos(phi)
    return load + curve.curvature * vehicle.curve_force
