"""The 3D model's track: two rails, each on its own vertical and lateral fasteners, over a
ballastless slab (the compiled kernel and its DOFs: `_track_kernel3d`).

From a vertical `TrackModel` (whole-track values: both rails at one support) each rail takes half:
rail mass, vertical bending stiffness EI, the vertical fastener k1, c1 and the lateral fastener
lateral_k1, lateral_c1; its lateral bending is half rail_lateral_bending_stiffness (60E1 about its
vertical axis, `track.RAIL_60E1_LATERAL_I` [verify]). Under both rails the slab of the vertical
model (per support: its mass m2, bending stiffness, subgrade k2, c2; the approach slabs' changes
of `track.mesh`). On the deck the slab moves with the deck: the fasteners stand on the deck at
their rail (the bridge's four rail shapes at the node) and load it. Off the deck the slab is
vertical only: laterally the fasteners stand on rigid ground [assumed] (D5.1 gives the subgrade's
vertical modulus only).

Start (`start_on_track`): the rails and the slab deflected under the wheels' forces at rest (Q and
Y of each wheel in the vehicle's start state, the creep forces at the run's speed with every
velocity zero, as the kernel's first step evaluates them), on rigid ground (every wheel starts on
the approach), carried along at the train's speed (`static_track_3d`: each node's inertia
-m V^2 w'' in the train's frame; the kernel starts every node at -V dw/dx); each wheelset moved
with its rails (bounce by the mean of its two rails' deflections, roll by their difference over
2 b0, sway by the mean lateral deflection, the treads' approach kept where the rails spread) and
the vehicle re-seated on them (static_state_3d, or in a curve steady_curving_state and a Newton
on the deflected rails themselves), repeated until the rails no longer move.

Time step (`track_time_step_3d`): STABILITY_FACTOR of the vertical model over a Gershgorin bound
of the highest circular frequency of a rail node (vertical: 48 EI / s^3 + 2 k1 + the wheel's Hertz
stiffness; lateral: 48 EI_z / s^3 + 2 k_l + the Hertz stiffness x sin^2 of the steepest contact
angle) and of a slab node, over the rail node's mass; and RAIL_DAMPING_FRACTION of the rail node's
m / c for its lateral damping (fastener plus the lateral creep f22 / V at the static wheel load that
the wheel's creepage applies to the rail's velocity).
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass

import numpy as np
import scipy.sparse
import scipy.sparse.linalg

from eurocheck.ttbi import _kernel3d
from eurocheck.ttbi._track_kernel import thomas_factors
from eurocheck.ttbi.errors3d import TTBI3DError
from eurocheck.ttbi.states3d import static_state_3d, steady_curving_state, wheelset_newton
from eurocheck.ttbi.track import STABILITY_FACTOR, TrackMesh, TrackModel, mesh

#: The rail node's lateral damping rate c / m (fastener and lateral creep f22 / V) times the step
#: at most: Zhai's explicit velocity update is stable below 1 (crossing3d.DAMPING_FRACTION keeps 4
#: of margin on the vehicle, 2 here). Tested on the D5.1 25 m bridge, HSLM-A3 at 200 km/h over an
#: alert-limit realisation: the running-safety and deck maxima at rate x step = 0.25, 0.5 and 0.8
#: agree within 0.2 %; at 0.25 the creep of the 35 kg rail node set a step 3.4 x the vertical model's.
RAIL_DAMPING_FRACTION = 0.5

#: Track beyond the extreme wheel positions [m] (as simulate.TRACK_MARGIN): the rails' free ends far from every wheel.
TRACK_MARGIN = 20.0


class Track3DError(TTBI3DError):
    """The track cannot be run by the 3D model, or its start state was not found."""


@dataclass(frozen=True)
class Track3D:
    """The two-rail track's arrays over its nodes x0 + j s (per rail where it says so) [SI]."""

    model: TrackModel
    mesh: TrackMesh
    rail_mass: np.ndarray  # per node, one rail [kg]
    EI_vertical: float  # one rail [N m2]
    EI_lateral: float
    k_v: np.ndarray  # per node, one rail [N/m]
    c_v: np.ndarray
    k_l: np.ndarray
    c_l: np.ndarray
    slab_mass: np.ndarray  # per node [kg], 0 on the deck (the slab moves with it)
    EI_slab: float
    k_s: np.ndarray  # subgrade per node [N/m]
    c_s: np.ndarray

    @property
    def n(self) -> int:
        return self.mesh.n

    @property
    def x(self) -> np.ndarray:
        return self.mesh.x


def check_track_3d(model: TrackModel) -> None:
    """Refuse what the 3D track does not model (Track3DError naming it)."""
    if model.ballasted:
        raise Track3DError(f"track '{model.name}': the 3D model runs the ballastless two-rail track only (ballasted track in 3D is not built)")
    if not model.slab_on_deck:
        raise Track3DError(f"track '{model.name}': the 3D model needs the slab moving with the deck")
    if model.rail_lateral_bending_stiffness <= 0.0 or model.lateral_k1 <= 0.0:
        raise Track3DError(f"track '{model.name}': the 3D model needs the rails' lateral bending stiffness and the lateral fastener stiffness")


def track_3d(model: TrackModel, start: float, end: float, deck_length: float) -> Track3D:
    """The two-rail track from `start` to `end` [m], supports on the deck ends (`track.mesh`)."""
    check_track_3d(model)
    m = mesh(model, start, end, deck_length)
    half = 0.5
    slab_mass = np.where(m.rigid_slab, 0.0, m.m2)
    lateral_k = np.full(m.n, half * model.lateral_k1)
    lateral_c = np.full(m.n, half * model.lateral_c1)
    return Track3D(model, m, half * m.m1, half * model.rail_bending_stiffness, half * model.rail_lateral_bending_stiffness,
                   half * m.k1, half * m.c1, lateral_k, lateral_c, slab_mass, model.slab_bending_stiffness, m.k2, m.c2)  # fmt: skip


def _element(track: Track3D, x: float) -> tuple[int, np.ndarray]:
    """The rail element holding x and the Hermite weights of (w_i, theta_i, w_i+1, theta_i+1)."""
    h = track.model.spacing
    f = (x - track.x[0]) / h
    i = int(np.clip(np.floor(f), 0, track.n - 2))
    xi = f - i
    x2, x3 = xi * xi, xi**3
    return i, np.array([1 - 3 * x2 + 2 * x3, h * (xi - 2 * x2 + x3), 3 * x2 - 2 * x3, h * (x3 - x2)])


def _beam_on_springs(track: Track3D, EI: float, rows: list):
    """Triplets of a Hermite chain of stiffness EI, its deflections in the n-block rows[0] of the
    system and its rotations in the n-block rows[1]."""
    from eurocheck.bridges.fe_beam import element_matrices

    n = track.n
    k, _ = element_matrices(EI, 1.0, track.model.spacing)
    e = np.arange(n - 1)
    w, t = rows[0] * n, rows[1] * n
    dofs = np.stack([w + e, t + e, w + e + 1, t + e + 1], axis=1)
    r = np.repeat(dofs, 4, axis=1).ravel()
    c = np.tile(dofs, (1, 4)).ravel()
    return r, c, np.tile(k.ravel(), n - 1)


def _springs(a, b, k):
    """Triplets of springs k between the DOFs a and b (b None: to the ground)."""
    if b is None:
        return a, a, k
    return np.concatenate([a, b, a, b]), np.concatenate([a, b, b, a]), np.concatenate([k, k, -k, -k])


def static_track_3d(track: Track3D, wheel_x: np.ndarray, Q: np.ndarray, Y: np.ndarray, speed: float = 0.0,
                    iterations: int = 60, tolerance: float = 1e-10) -> tuple[np.ndarray, np.ndarray]:  # fmt: skip
    """Track DOFs (5 n, the kernel's rows) and rail rotations (5 n) under the wheels' forces at
    rest, Q (down) and Y (right) of wheel 2 j + side at wheel_x[j] [m, N], on rigid ground:
    the time integration's stiffness (Hermite elements, their rotations kept as unknowns here: the
    same solution), the slab's deck nodes on the subgrade as well (no wheel is near the deck).

    speed V > 0: the deflection carried along at V (in the train's frame w(x - V t)), each node
    mass m with the inertia force - m V^2 w'' (w'' the nodes' second difference), by fixed-point
    iteration until the deflection changes by less than `tolerance` x its largest value (the
    inertia is (V / V_cr)^2 of the stiffness: a few per cent at 390 km/h on the D5.1 track)."""
    n = track.n
    idx = np.arange(n)
    deflection, rotation = np.zeros(5 * n), np.zeros(5 * n)
    # vertical: both rails and the slab, blocks (zL, zR, slab, thL, thR, thS)
    parts = [_beam_on_springs(track, track.EI_vertical, [0, 3]), _beam_on_springs(track, track.EI_vertical, [1, 4])]
    if track.EI_slab > 0:
        parts.append(_beam_on_springs(track, track.EI_slab, [2, 5]))
    else:
        parts.append((5 * n + idx, 5 * n + idx, np.ones(n)))
    parts += [_springs(idx, 2 * n + idx, track.k_v), _springs(n + idx, 2 * n + idx, track.k_v), _springs(2 * n + idx, None, track.k_s)]
    f = np.zeros(6 * n)
    for j, x in enumerate(wheel_x):
        i, weights = _element(track, x)
        for side in range(2):
            f[[side * n + i, (3 + side) * n + i, side * n + i + 1, (3 + side) * n + i + 1]] += Q[2 * j + side] * weights
    masses = np.concatenate([track.rail_mass, track.rail_mass, track.slab_mass])
    vertical = _moving_solve(parts, 6 * n, f, masses, 3, n, track.model.spacing, speed, iterations, tolerance)
    deflection[: 2 * n], deflection[4 * n :] = vertical[: 2 * n], vertical[2 * n : 3 * n]
    rotation[: 2 * n], rotation[4 * n :] = vertical[3 * n : 5 * n], vertical[5 * n :]
    # lateral: each rail on its fasteners, blocks (y, theta)
    parts = [_beam_on_springs(track, track.EI_lateral, [0, 1]), _springs(idx, None, track.k_l)]
    for side in range(2):
        f = np.zeros(2 * n)
        for j, x in enumerate(wheel_x):
            i, weights = _element(track, x)
            f[[i, n + i, i + 1, n + i + 1]] += Y[2 * j + side] * weights
        lateral = _moving_solve(parts, 2 * n, f, track.rail_mass, 1, n, track.model.spacing, speed, iterations, tolerance)
        deflection[(2 + side) * n : (3 + side) * n], rotation[(2 + side) * n : (3 + side) * n] = lateral[:n], lateral[n:]
    return deflection, rotation


def _moving_solve(parts, size, f, masses, beams, n, spacing, speed, iterations, tolerance):
    """K x = f - m V^2 (second difference of each of the `beams` deflection blocks of x) / s^2
    (`static_track_3d`), K from the triplets `parts`."""
    rows = np.concatenate([p[0] for p in parts])
    cols = np.concatenate([p[1] for p in parts])
    vals = np.concatenate([p[2] for p in parts])
    solve = scipy.sparse.linalg.factorized(scipy.sparse.csc_matrix((vals, (rows, cols)), shape=(size, size)))
    x = solve(f)
    if speed == 0.0:
        return x
    for _ in range(iterations):
        w = x[: beams * n].reshape(beams, n)
        second = np.zeros_like(w)
        second[:, 1:-1] = w[:, 2:] - 2.0 * w[:, 1:-1] + w[:, :-2]
        inertia = np.zeros(size)
        inertia[: beams * n] = -masses * speed**2 * second.ravel() / spacing**2
        new = solve(f + inertia)
        change = np.max(np.abs(new - x))
        x = new
        if change <= tolerance * max(np.max(np.abs(x)), 1e-300):
            return x
    raise Track3DError(f"the track's deflection moving at {3.6 * speed:.0f} km/h did not converge (the speed is near the track's critical speed)")


def rail_at(track: Track3D, w: np.ndarray, theta: np.ndarray, row: int, x: float) -> float:
    """Rail row `row` (the kernel's R_Z_LEFT ..) at x by Hermite interpolation [m]."""
    i, weights = _element(track, x)
    n = track.n
    return float(weights @ np.array([w[row * n + i], theta[row * n + i], w[row * n + i + 1], theta[row * n + i + 1]]))


def wheel_forces_at_rest(vehicle, contact, u: np.ndarray, speed: float, curvature: float, rails: np.ndarray | None = None) -> tuple[np.ndarray, np.ndarray]:
    """Q (down) and Y (right) per wheel in the state u with every velocity zero, the creep forces
    at `speed` (as the kernel evaluates them) [N]; on the rails' displacements `rails` (n_ws, 4:
    z left, z right, y left, y right at each wheelset [m]), None: level, undisplaced rails."""
    Q, Y = np.zeros(2 * vehicle.b0.size), np.zeros(2 * vehicle.b0.size)
    for j in range(vehicle.b0.size):
        q = _wheelset_values(vehicle, j, u)
        for i in range(2):
            out = _side_contact(vehicle, contact, j, i, q, None if rails is None else rails[j], speed, curvature)
            Q[2 * j + i], Y[2 * j + i] = -out[1], -out[0]
    return Q, Y


def _wheelset_values(vehicle, j: int, u: np.ndarray) -> np.ndarray:
    """(y, z, roll, yaw) of wheelset j in u, 0 where it lacks the freedom."""
    row = vehicle.wheelset_dofs[j]
    return np.where(row >= 0, u[np.maximum(row, 0)], 0.0)


def _side_contact(vehicle, contact, j: int, i: int, q: np.ndarray, rails_j: np.ndarray | None, speed: float, curvature: float) -> np.ndarray:
    """The kernel's contact of wheel side i of wheelset j at rest (q: its y, z, roll, yaw) on the
    rails rails_j (z left, z right, y left, y right; None level): (F_y, F_z, M_roll, M_yaw) on the wheelset."""
    c = contact
    z_rail, y_rail = (0.0, 0.0) if rails_j is None else (float(rails_j[i]), float(rails_j[2 + i]))
    s = vehicle.b0[j] if i == 1 else -vehicle.b0[j]
    work = np.zeros(6)
    _kernel3d._wheel_contact(i, s, vehicle.r0[j], float(speed), float(q[1]), float(q[0]), float(q[2]), 0.0, 0.0, float(q[3]), 0.0, z_rail, y_rail, 0.0,
                             c.e, c.gamma, c.radius, c.y0, c.dy, c.c_h, c.c_h ** (2 / 3), c.k11, c.k22, c.k23, c.k33, c.mu, curvature, work)  # fmt: skip
    return work[:4].copy()


def _rails_at_wheelsets(track: Track3D, w: np.ndarray, theta: np.ndarray, wheel_x: np.ndarray) -> np.ndarray:
    """(n_ws, 4): the rails' z left, z right, y left, y right at each wheelset [m]."""
    return np.array([[rail_at(track, w, theta, row, x) for row in range(4)] for x in wheel_x])


def _steady_on_rails(vehicle, contact, loads: np.ndarray, u: np.ndarray, rails: np.ndarray, speed: float, curvature: float,
                     iterations: int = 30, tolerance: float = 1e-12) -> np.ndarray:  # fmt: skip
    """loads - K u + contact(u on `rails`) = 0 on every DOF, the contact at rest, by
    states3d.wheelset_newton (the scheme of steady_curving_state, on displaced rails)."""

    def wheelset_force(j, q):
        return sum(_side_contact(vehicle, contact, j, i, q, rails[j], speed, curvature) for i in range(2))

    try:
        return wheelset_newton(vehicle, loads, u, wheelset_force, iterations, tolerance, "no steady state of the vehicle on the deflected track found")
    except TTBI3DError as exc:
        raise Track3DError(str(exc)) from exc


def _rail_shift(vehicle, contact, track: Track3D, w: np.ndarray, theta: np.ndarray, wheel_x: np.ndarray, v: np.ndarray) -> np.ndarray:
    """Delta: the wheelset DOFs' move (bounce, roll, sway) that keeps every tread's approach of the
    state v on level rails on the deflected rails w, theta (module docstring); zero elsewhere."""
    from eurocheck.ttbi._track_kernel3d import R_Y_LEFT, R_Z_LEFT

    grid = contact.y0 + contact.dy * np.arange(contact.e.shape[2])
    shift = np.zeros(v.size)
    for j, (dy, dz, droll, _) in enumerate(vehicle.wheelset_dofs):
        z = [rail_at(track, w, theta, R_Z_LEFT + i, wheel_x[j]) for i in range(2)]
        y = [rail_at(track, w, theta, R_Y_LEFT + i, wheel_x[j]) for i in range(2)]
        y_w = float(v[dy]) if dy >= 0 else 0.0
        sway = 0.5 * (y[0] + y[1]) if dy >= 0 else 0.0
        # the tread's approach e(y_w - y_rail) changes where the rail moves sideways: take it out
        t = [z[i] - (np.interp(y_w + sway - y[i], grid, contact.e[i, 0]) - np.interp(y_w, grid, contact.e[i, 0])) for i in range(2)]
        if droll >= 0:
            shift[dz] = 0.5 * (t[0] + t[1])
            shift[droll] = (t[1] - t[0]) / (2.0 * vehicle.b0[j])
        else:
            shift[dz] = 0.5 * (t[0] + t[1])
        if dy >= 0:
            shift[dy] = sway
    return shift


def start_on_track(vehicle, contact, track: Track3D, wheel_x: np.ndarray, loads: np.ndarray, u: np.ndarray, speed: float, curvature: float,
                   reseat: bool = True, moving: bool = True, iterations: int = 10, tolerance: float = 1e-12) -> tuple[np.ndarray, np.ndarray, np.ndarray]:  # fmt: skip
    """The vehicle's start state and the track's static deflection and rotations under it.

    u: the state on level, undisplaced rails under `loads` (gravity, or the curve's loads). The
    track takes the wheels' forces at rest (`wheel_forces_at_rest`); the wheelsets move with
    their rails by Delta (`_rail_shift`). With `reseat` the vehicle is re-seated on the deflected
    rails: in v = u - Delta the contact is that of level rails, so v is the level-rail state under
    loads - K Delta (states3d.static_state_3d, or steady_curving_state in a curve); repeated
    until Delta changes by less than `tolerance` [m] (the rails' deflection hardly depends on it).
    In a curve the result is then polished on the deflected rails themselves (`_curving_on_track`).
    Without `reseat` (a given initial state) u is only moved by Delta. `moving`: the deflection
    carried along at `speed` (static_track_3d), else the static one."""
    K = vehicle.stiffness.tocsr()
    v = np.array(u, dtype=float)
    shift = np.zeros_like(v)
    for _ in range(iterations):
        Q, Y = wheel_forces_at_rest(vehicle, contact, v, speed, curvature)
        w, theta = static_track_3d(track, wheel_x, Q, Y, speed if moving else 0.0)
        new_shift = _rail_shift(vehicle, contact, track, w, theta, wheel_x, v)
        converged = np.max(np.abs(new_shift - shift)) < tolerance
        shift = new_shift
        if converged or not reseat:
            if reseat and curvature != 0.0:
                return _curving_on_track(vehicle, contact, track, wheel_x, loads, v + shift, w, theta, speed, curvature, moving)
            return v + shift, w, theta
        shifted = loads - K @ shift
        if curvature == 0.0:
            v = static_state_3d(dataclasses.replace(vehicle, gravity=shifted), contact)
        else:
            v = steady_curving_state(vehicle, contact, shifted, curvature, v)
    raise Track3DError("no static state of the vehicle on the deflected track found")


def _curving_on_track(vehicle, contact, track: Track3D, wheel_x, loads, u, w, theta, speed, curvature, moving, iterations=10, tolerance=1e-10):
    """In a curve: the start of `start_on_track` polished on the deflected rails themselves (the
    two rails spread apart under the curving forces, which moving the wheelset cannot follow on
    both): Newton on the vehicle on the rails of the last track solve (`_steady_on_rails`), the
    track again under the new wheel forces, until the rails move by less than `tolerance` [m]."""
    for _ in range(iterations):
        rails = _rails_at_wheelsets(track, w, theta, wheel_x)
        u = _steady_on_rails(vehicle, contact, loads, u, rails, speed, curvature)
        Q, Y = wheel_forces_at_rest(vehicle, contact, u, speed, curvature, rails)
        w, theta = static_track_3d(track, wheel_x, Q, Y, speed if moving else 0.0)
        if np.max(np.abs(_rails_at_wheelsets(track, w, theta, wheel_x) - rails)) < tolerance:
            return u, w, theta
    raise Track3DError("no steady curving state of the vehicle on the deflected track found")


def track_time_step_3d(track: Track3D, contact, vehicle, Q0: np.ndarray, speed: float) -> float:
    """The track's step (module docstring) [s]."""
    s = track.model.spacing
    m1 = float(np.min(track.rail_mass))
    steepest = float(np.nanmax(np.abs(np.where(np.isnan(contact.e), np.nan, contact.gamma))))
    N = max(float(np.max(Q0)), 1.0)
    k_n = 1.5 * float(np.max(contact.c_h)) ** (2 / 3) * N ** (1 / 3)
    omega2 = [
        (48 * track.EI_vertical / s**3 + 2 * float(np.max(track.k_v)) + k_n) / m1,
        (48 * track.EI_lateral / s**3 + 2 * float(np.max(track.k_l)) + k_n * math.sin(steepest) ** 2) / m1,
    ]
    slab = track.slab_mass > 0
    if np.any(slab):
        omega2.append(float(np.max((48 * track.EI_slab / s**3 + 2 * (2 * track.k_v[slab] + track.k_s[slab])) / track.slab_mass[slab])))
    dt = STABILITY_FACTOR / math.sqrt(max(omega2))
    f22 = float(np.max(contact.k22)) * N ** (2 / 3)
    rate = (float(np.max(track.c_l)) + f22 / speed) / m1
    return min(dt, RAIL_DAMPING_FRACTION / rate) if rate > 0 else dt


def node_shapes(bridge, track: Track3D) -> tuple[int, np.ndarray]:
    """The first deck node and the four rail shapes at the deck nodes, (n_on, 4, n_modes)."""
    from eurocheck.ttbi.crossing3d import _point_shapes

    on = np.flatnonzero(track.mesh.on_bridge)
    x = np.clip(track.x[on], 0.0, bridge.deck_length)
    shapes = np.stack([_point_shapes(bridge, x, c) for c in range(4)], axis=1)
    if not bridge.lateral:
        shapes[:, 2:] = 0.0
    return int(on[0]), np.ascontiguousarray(shapes)


def reciprocal(mass: np.ndarray) -> np.ndarray:
    """1 / mass, zero where there is none (the kernel multiplies)."""
    return np.where(mass > 0.0, 1.0 / np.maximum(mass, 1e-300), 0.0)


def kernel_arguments(track: Track3D, bridge) -> tuple:
    """The track's arguments of `_track_kernel3d.integrate3d_track`, x0 .. node_phi."""
    first, shapes = node_shapes(bridge, track)
    return (
        float(track.x[0]), float(track.model.spacing), *thomas_factors(track.n), reciprocal(track.rail_mass), float(track.EI_vertical), float(track.EI_lateral),
        track.k_v, track.c_v, track.k_l, track.c_l, reciprocal(track.slab_mass), float(track.EI_slab), track.k_s, track.c_s,
        np.ascontiguousarray(track.mesh.on_bridge), first, shapes,
    )  # fmt: skip
