"""One train crossing a bridge in 3D: two rails, vehicles in lateral, vertical, roll and yaw,
wheel-rail contact with creep (the compiled kernel and its frame and signs: `_kernel3d`).

Inputs are plain arrays (frozen dataclasses below): a modal bridge with four rail shapes, a
linear multibody vehicle (diagonal mass, CSR stiffness and damping, gravity and preload vector),
contact tables per wheel side, irregularities per rail. "Track none": the rails sit rigidly on
the deck, on rigid ground off it; a `TrackModel` (`track`) runs each rail as its own beam on
vertical and lateral fasteners over the slab or on sleepers and ballast (`track3d`, kernel
`_track_kernel3d`). The
vertical-plane vehicle is the 3D vehicle with its lateral, roll and yaw freedoms absent
(`from_vertical`).

Time step (`time_step_3d`): STEP_FRACTION of the shortest period among the suspensions (K_ii /
m_i), the linearised Hertz contact on the wheelsets' bounce and roll (k_n = 1.5 C_H^(2/3) N^(1/3)
at the static wheel load) and the flange's lateral stiffness k_n sin^2(gamma) (steepest tabulated
angle, at the static wheel load); and at most DAMPING_FRACTION of m / c for every damper-like
term: the suspension's C_ii, the lateral creep f22 / V and the yaw creep f11 b0^2 / V. The creep
terms are first-order (a force proportional to a velocity); the explicit velocity update of Zhai's
scheme (Adams-Bashforth 2 on v' = -(c/m) v) is stable for c dt / m < 1, so the step keeps a margin
of 4. At low speeds the creep damping sets the step (f22 / V grows as V falls).

Curve (`Curve`, optional): a constant radius with cant over the whole model, computed in the
track-following frame of each body (its DOFs measured from its own place on the canted curve):
constant generalised forces replace gravity (`states3d.curve_loads`: weight and centrifugal force on the
track plane, the suspensions' pre-strain of the curved frames) and the kernel adds the curve's
kinematic creepages; the run starts from the steady curving state (`states3d.steady_curving_state`).
Equations and their sources: docs/vehicles-3d.md, "Steady curving".
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import scipy.interpolate
import scipy.sparse

from eurocheck.interrupts import deferred_interrupts
from eurocheck.ttbi import _kernel, _kernel3d
from eurocheck.ttbi.errors3d import CrossingNotCompleted, TTBI3DError
from eurocheck.ttbi.states3d import curve_loads, curving_start, static_state_3d, static_state_on_rails, static_wheel_loads

STEP_FRACTION = 1.0 / 40.0
DAMPING_FRACTION = 0.25
MAX_STEP = 5e-4  # [s]


@dataclass(frozen=True)
class Bridge3D:
    """Modes and the four rail shapes on common breakpoints xb [m]: coefficients (4, n_pieces,
    4, n_modes) [1/sqrt(kg) per m^a]: vertical at the left rail, at the right rail, lateral at
    the left rail, at the right rail (y right positive). lateral False: no lateral coupling."""

    omega: np.ndarray  # [rad/s]
    zeta: np.ndarray  # [-]
    xb: np.ndarray
    coefficients: np.ndarray
    deck_length: float
    lateral: bool

    @classmethod
    def from_modal(cls, bridge) -> "Bridge3D":
        """From a `ModalBridge` (its rail shapes where it has them; lateral shapes negated: the
        bridge modules count lateral positive towards the left rail)."""
        vertical = bridge.rails if bridge.rails is not None else (bridge.shapes, bridge.shapes)
        pieces = list(vertical) + (list(bridge.lateral_rails) if bridge.lateral_rails is not None else [])
        xb = pieces[0].breakpoints
        if any(p.breakpoints.shape != xb.shape or not np.allclose(p.breakpoints, xb) for p in pieces):
            raise TTBI3DError("the rail shapes must share their breakpoints")
        coefficients = np.zeros((4, xb.size - 1, 4, bridge.n_modes))
        for c, p in enumerate(pieces):
            coefficients[c] = (-1.0 if c >= 2 else 1.0) * p.coefficients.transpose(1, 2, 0)
        return cls(bridge.angular_frequencies, bridge.damping_ratios, xb, coefficients, bridge.deck_length, bridge.lateral_rails is not None)


@dataclass(frozen=True)
class Vehicle3D:
    """A linear multibody train: f = gravity - K u - C u' on its DOFs u [m, rad].

    wheelset_dofs (n_ws, 4): DOF of each wheelset's y, z, roll, yaw (-1 = absent; z required);
    wheelset_offsets: behind the first wheelset [m]; b0: half the contact-point spacing [m];
    r0: nominal rolling radius [m]. Carbody accelerations: each channel a list of (DOF, coefficient)
    pairs, e.g. [(z, 1), (pitch, -a)] for the vertical acceleration a metres ahead of the centre.
    """

    mass: np.ndarray  # [kg, kg m2]
    stiffness: scipy.sparse.csr_matrix
    damping: scipy.sparse.csr_matrix
    gravity: np.ndarray  # [N, N m]
    wheelset_offsets: np.ndarray
    wheelset_dofs: np.ndarray
    b0: np.ndarray
    r0: np.ndarray
    vertical_channels: tuple = ()
    lateral_channels: tuple = ()
    #: per body, its sway and bounce DOF (n_bodies, 2; -1 absent) and the suspensions' force on the
    #: undisplaced bodies per unit curvature [N m, N m^2] (vehicles_3d.curve_force): for a curve only
    body_dofs: np.ndarray | None = None
    curve_force: np.ndarray | None = None

    @property
    def length(self) -> float:
        return float(np.max(self.wheelset_offsets))


@dataclass(frozen=True)
class Curve:
    """A constant horizontal curve with cant over the whole model (on and off the bridge).

    radius [m]: positive for a curve to the RIGHT (the centre of curvature on the +y side, the
    left rail the outer one), negative to the left; cant [m]: the height of the outer rail over the
    inner one, the rails' centre distance s = 2 b0 apart, so that the track plane is rolled by
    phi_t = asin(cant / s) (right side down in a right curve: positive roll)."""

    radius: float
    cant: float = 0.0

    @property
    def curvature(self) -> float:
        """1 / radius [1/m] (positive: to the right)."""
        return 1.0 / self.radius

    def cant_angle(self, b0: float) -> float:
        """phi_t [rad]: the track plane's roll, positive (right side down) in a right curve."""
        if not 0.0 <= self.cant < 2.0 * b0:
            raise TTBI3DError(f"the cant {1e3 * self.cant:.4g} mm must lie between 0 and the rail-centre distance 2 b0 = {2e3 * b0:.4g} mm")
        return math.copysign(math.asin(self.cant / (2.0 * b0)), self.radius)


@dataclass(frozen=True)
class ContactTables:
    """Contact per wheel side (0 left, 1 right) and point k (0 tread, 1 flange) against the
    wheel's lateral offset from its rail y0 + dy i [m]: approach e [m] (NaN: point absent), contact
    angle gamma [rad], rolling radius [m], all (2, n_points, n_grid); Hertz constant c_h
    [N/m^1.5] and Kalker's k11, k22 [N^(1/3)], k23 [m], k33 [m^2 N^(-1/3)] (2, n_points); mu [-]."""

    y0: float
    dy: float
    e: np.ndarray
    gamma: np.ndarray
    radius: np.ndarray
    c_h: np.ndarray
    k11: np.ndarray
    k22: np.ndarray
    k23: np.ndarray
    k33: np.ndarray
    mu: float

    def at(self, side: int, point: int, y: float) -> tuple[float, float, float]:
        grid = self.y0 + self.dy * np.arange(self.e.shape[2])
        return tuple(float(np.interp(y, grid, a[side, point])) for a in (self.e, self.gamma, self.radius))


@dataclass(frozen=True)
class RailIrregularities:
    """Per-rail irregularities on the uniform grid x0 + dx i [m]: vertical z (dip positive) and
    lateral y (right positive) of the left and right rail [m]."""

    x0: float
    dx: float
    z_left: np.ndarray
    z_right: np.ndarray
    y_left: np.ndarray
    y_right: np.ndarray

    def arrays(self) -> np.ndarray:
        """(4, n): rows z_left, z_right, y_left, y_right (the kernel's Z_LEFT .. Y_RIGHT)."""
        return np.ascontiguousarray(np.vstack([self.z_left, self.z_right, self.y_left, self.y_right]), dtype=float)


@dataclass(frozen=True)
class Crossing3DResult:
    """Samples of one 3D crossing: Q (down) and Y (right) per wheel, left then right of each
    wheelset (n_wheels, n_t) [N]; wheelset offsets from the track centre (n_ws, n_t) [m]; deck
    vertical and lateral displacement and acceleration at the points (n_points, n_t) [m, m/s2];
    carbody accelerations per channel [m/s2]; per wheel the samples (steps) in flange contact and off the rail."""

    time: np.ndarray
    speed: float
    x_front0: float
    Q: np.ndarray
    Y: np.ndarray
    static_Q: np.ndarray
    wheelset_offset: np.ndarray
    deck_vertical: np.ndarray
    deck_vertical_acceleration: np.ndarray
    deck_lateral: np.ndarray
    deck_lateral_acceleration: np.ndarray
    carbody_vertical: np.ndarray
    carbody_lateral: np.ndarray
    flange_steps: np.ndarray
    lift_off_steps: np.ndarray
    time_step: float
    final_state: np.ndarray


def from_vertical(vehicle, b0: float = 0.75, r0: float = 0.43) -> Vehicle3D:
    """A vertical-plane `VehicleTrain` as the 3D vehicle with its lateral, roll and yaw freedoms
    absent: the same DOFs, each wheel(set) a wheelset of two wheels b0 [m] apart, radius r0 [m]."""
    mass, K, C = vehicle.matrices()
    bounce, pitch = vehicle.dof_index()
    dofs = np.full((len(vehicle.wheels), 4), -1, dtype=np.int64)
    dofs[:, 1] = bounce[list(vehicle.wheels)]
    channels = []
    for c, at in vehicle.pivots:
        pairs = [(int(bounce[c]), 1.0)]
        if pitch[c] >= 0:
            pairs.append((int(pitch[c]), vehicle.lever(c, at)))
        channels.append(tuple(pairs))
    n = dofs.shape[0]
    return Vehicle3D(
        mass, scipy.sparse.csr_matrix(K), scipy.sparse.csr_matrix(C), vehicle.gravity(), vehicle.wheel_offsets.astype(float),
        dofs, np.full(n, b0), np.full(n, r0), tuple(channels), (),
    )


def flat_contact(c_h: float, r0: float, y_range: float = 0.02) -> ContactTables:
    """Tread contact only, no conicity, no creep (the vertical-plane model's contact): each wheel
    takes the Hertz constant c_h [N/m^1.5]; pass half the vertical model's constant to match its one
    contact per wheelset (same approach, half the force on each of two wheels)."""
    shape = (2, 1, 3)
    zeros = np.zeros((2, 1))
    return ContactTables(-y_range, y_range, np.zeros(shape), np.zeros(shape), np.full(shape, r0), np.full((2, 1), c_h), zeros, zeros, zeros, zeros, 0.0)


def conical_contact(conicity: float, r0: float, c_h: float, k11: float, k22: float, k23: float = 0.0, k33: float = 0.0, mu: float = 0.3,
                    flange_angle: float | None = None, clearance: float | None = None, y_range: float = 0.03, n: int = 601) -> ContactTables:  # fmt: skip
    """A conical wheel of conicity lambda [-] on a knife-edge rail, with an optional flange of
    angle beta [rad] touching after the flangeway clearance g [m] (its approach continues the tread
    at y = g and rises as tan beta per metre beyond; the flange radius the same). Right wheel:
    e_1 = lambda y, gamma_1 = atan lambda, r_1 = r0 + lambda y; the left wheel mirrored.
    Simplified model, Iwnicki (ed., 2006), Handbook of Railway Vehicle Dynamics, ch. 3."""
    y = np.linspace(-y_range, y_range, n)
    points = 1 if flange_angle is None else 2
    e, gamma, radius = np.zeros((2, points, n)), np.zeros((2, points, n)), np.zeros((2, points, n))
    for side, sign in ((0, -1.0), (1, 1.0)):
        yy = sign * y  # the offset towards this wheel's flange
        e[side, 0], gamma[side, 0], radius[side, 0] = conicity * yy, sign * np.arctan(conicity), r0 + conicity * yy
        if flange_angle is not None:
            rise = conicity * clearance + np.tan(flange_angle) * (yy - clearance)
            e[side, 1], gamma[side, 1], radius[side, 1] = rise, sign * flange_angle, r0 + rise
    full = lambda v: np.full((2, points), float(v))  # noqa: E731
    return ContactTables(float(y[0]), float(y[1] - y[0]), e, gamma, radius, full(c_h), full(k11), full(k22), full(k23), full(k33), float(mu))


def time_step_3d(vehicle: Vehicle3D, contact: ContactTables, speed: float, Q0: np.ndarray, rigid: bool = False) -> float:
    """The step rule of the module docstring [s]; with `rigid` contact the wheelsets' bounce, set by
    the rails, and the contact set no limit."""
    m = vehicle.mass
    k_diag = vehicle.stiffness.diagonal().copy()
    c_diag = vehicle.damping.diagonal().copy()
    steepest = np.nanmax(np.abs(np.where(np.isnan(contact.e), np.nan, contact.gamma)))
    for j, (dy, dz, droll, dyaw) in enumerate(vehicle.wheelset_dofs if not rigid else ()):
        for i in range(2):
            N = max(Q0[2 * j + i], 1.0)
            k_n = 1.5 * np.max(contact.c_h[i]) ** (2 / 3) * N ** (1 / 3)
            f22 = np.max(contact.k22[i]) * N ** (2 / 3)
            f11 = np.max(contact.k11[i]) * N ** (2 / 3)
            k_diag[dz] += k_n
            if droll >= 0:
                k_diag[droll] += k_n * vehicle.b0[j] ** 2
                c_diag[droll] += f22 * vehicle.r0[j] ** 2 / speed
            if dy >= 0:
                k_diag[dy] += k_n * np.sin(steepest) ** 2
                c_diag[dy] += f22 / speed
            if dyaw >= 0:
                c_diag[dyaw] += f11 * vehicle.b0[j] ** 2 / speed
    free = np.ones(m.size, dtype=bool)
    if rigid:
        free[vehicle.wheelset_dofs[:, 1]] = False
    omega = float(np.sqrt(np.max(k_diag[free] / m[free], initial=0.0)))
    dt = min(MAX_STEP, STEP_FRACTION * 2 * np.pi / omega) if omega > 0 else MAX_STEP
    rate = float(np.max(c_diag[free] / m[free], initial=0.0))
    return min(dt, DAMPING_FRACTION / rate) if rate > 0 else dt


def sides_mirror(bridge: Bridge3D, vehicle: Vehicle3D, contact: ContactTables, irr: np.ndarray, curvature: float) -> bool:
    """Whether every right wheel meets exactly what its left wheel meets, so that the kernels may
    give it the left wheel's contact: both sides' contact tables equal, every contact angle zero
    (no lateral force, and no spin on straight track), no lateral, roll or yaw freedom of a
    wheelset (the copied roll moment s F_z - r F_y and yaw moment -s F_x - M_sp cos gamma have
    the other sign on the right wheel: no DOF may take them), both rails' irregularities equal,
    the deck's vertical shapes at both rails equal and no lateral ones. The vertical-plane
    vehicle on flat treads (`from_vertical`, `flat_contact`) on a bridge without torsion. On
    rigid rails the numbers are those of computing both sides; on the track, those of computing
    both sides from the two rail seats' mean start (`track3d.mirrored_seats`)."""
    c = contact
    tables = all(np.array_equal(a[0], a[1], equal_nan=True) for a in (c.e, c.gamma, c.radius, c.c_h, c.k11, c.k22, c.k23, c.k33))
    flat = not np.any(c.gamma[~np.isnan(c.e)])
    freedoms = bool(np.any(vehicle.wheelset_dofs[:, [0, 2, 3]] >= 0))
    rails = np.array_equal(irr[_kernel3d.Z_LEFT], irr[_kernel3d.Z_RIGHT]) and np.array_equal(irr[_kernel3d.Y_LEFT], irr[_kernel3d.Y_RIGHT])
    deck = not bridge.lateral and np.array_equal(bridge.coefficients[0], bridge.coefficients[1])
    return bool(tables and flat and not freedoms and rails and deck and curvature == 0.0)


def _channels(channels) -> tuple[np.ndarray, np.ndarray]:
    width = max([len(c) for c in channels] + [1])
    dofs = np.full((len(channels), width), -1, dtype=np.int64)
    coefficients = np.zeros((len(channels), width))
    for c, pairs in enumerate(channels):
        for t, (dof, coefficient) in enumerate(pairs):
            dofs[c, t], coefficients[c, t] = dof, coefficient
    return dofs, coefficients


def _point_shapes(bridge: Bridge3D, points: np.ndarray, component: int) -> np.ndarray:
    """Shapes of the rail `component` (0..3) at the output points, (n_points, n_modes)."""
    xb, c = bridge.xb, bridge.coefficients[component]
    e = np.clip(np.searchsorted(xb, points, side="right") - 1, 0, xb.size - 2)
    xi = (points - xb[e])[:, None]
    values = c[e, 0] + xi * (c[e, 1] + xi * (c[e, 2] + xi * c[e, 3]))
    return np.ascontiguousarray(np.where(((points >= xb[0]) & (points <= xb[-1]))[:, None], values, 0.0))


def crossing3d(
    bridge: Bridge3D,
    vehicle: Vehicle3D,
    contact: ContactTables,
    speed: float,
    points,
    irregularities: RailIrregularities | None = None,
    approach: float = 100.0,
    time_step: float | None = None,
    out_every: int | None = None,
    duration: float | None = None,
    initial_state: tuple[np.ndarray, np.ndarray] | None = None,
    curve: Curve | None = None,
    track=None,
    track_moving_start: bool = True,
    rigid: bool = False,
) -> Crossing3DResult:
    """Simulate the train from `approach` metres before the deck (its first wheelset) until its
    last is `approach` metres past it (or for `duration` seconds), from the static state or from
    `initial_state` (u, u'). Deck outputs at `points` [m]: the mean of the two rails' shapes.
    The static state is on level rails: fade the irregularities in from where the first wheelset
    starts (as `simulate.faded_profile`), else the start adds a transient.

    `curve`: a constant curve with cant over the whole model, in the track-following frame (Q
    normal to the track plane, Y in it; `curve_loads`, and the creepages' curve terms in the
    kernel). The run starts from the steady curving state at this speed (`states3d.steady_curving_state`;
    `initial_state` overrides it); static_Q (Q0 of the unloading) stays the level, straight
    track's. A curve of infinite radius takes the straight-track path unchanged.

    `track`: a `TrackModel` run as the two-rail track of `track3d` (each rail on its own vertical
    and lateral fasteners, the slab or the sleepers under them); None: the rails rigid on the deck
    and on rigid ground off it. On the track the run starts from the static deflection under the
    wheels' forces at rest (`track3d.static_track_3d`; `initial_state` sets the vehicle's state
    before it is moved onto the rails) and the step is also the track's (`track3d.track_time_step_3d`).
    The deflection moves with the train: every track node starts at -V dw/dx (`track_moving_start`;
    False starts the track at rest, as the vertical-plane model does, which adds a start transient
    of several per cent of the wheel loads there).

    `rigid`: rigid contact (`_kernel3d` module docstring: each wheelset follows the mean height of
    its rails, for validation against moving masses), for wheelsets without lateral, roll and yaw
    DOFs on rigid rails and straight track; the contact tables are not read, the static state has
    the wheelsets on the level rails (`states3d.static_state_on_rails`)."""
    if speed <= 0:
        raise TTBI3DError("the speed must be positive")
    points = np.atleast_1d(np.asarray(points, dtype=float))
    if rigid:
        _check_rigid(vehicle, curve, track)
        u_static, Q0 = static_state_on_rails(vehicle)
    else:
        u_static = static_state_3d(vehicle, contact)
        Q0 = static_wheel_loads(vehicle, contact, u_static)
    gravity, curvature = vehicle.gravity, 0.0
    if curve is not None:
        gravity, curvature = curve_loads(vehicle, curve, speed), curve.curvature
        if curvature != 0.0 and initial_state is None:  # (an infinite radius adds exact zeros to gravity)
            u_static = curving_start(vehicle, contact, gravity, curve, speed)
    if initial_state is None:
        u, ud = u_static, np.zeros_like(u_static)
    else:
        u, ud = (np.array(state, dtype=float) for state in initial_state)
    if track is not None:
        return _crossing_on_track(bridge, vehicle, contact, speed, points, irregularities, approach, time_step, out_every, duration, u, ud, Q0, gravity, curvature, track, initial_state is None, track_moving_start)
    dt = time_step if time_step is not None else time_step_3d(vehicle, contact, speed, Q0, rigid)
    route = 2 * approach + bridge.deck_length + vehicle.length
    n_steps = int(np.ceil((route / speed if duration is None else duration) / dt))
    stride = out_every if out_every is not None else max(1, int(np.floor(1.0 / (2000.0 * dt))))
    if irregularities is None:
        irregularities = RailIrregularities(-approach - 1.0, 1.0, *np.zeros((4, 4)))
    irr = irregularities.arrays()
    K, C = vehicle.stiffness.tocsr(), vehicle.damping.tocsr()
    channels = _channels(tuple(vehicle.vertical_channels) + tuple(vehicle.lateral_channels))
    point_v = 0.5 * (_point_shapes(bridge, points, 0) + _point_shapes(bridge, points, 1))
    point_l = 0.5 * (_point_shapes(bridge, points, 2) + _point_shapes(bridge, points, 3))
    propagator = _kernel.modal_propagator(bridge.omega, bridge.zeta, dt)
    x_front0 = -approach
    c = contact
    with deferred_interrupts():  # a Ctrl-C inside compiled code can crash the process
        out = _kernel3d.integrate3d(
            bridge.omega, bridge.zeta, propagator, bridge.xb, np.ascontiguousarray(bridge.coefficients), float(bridge.deck_length), bool(bridge.lateral),
            sides_mirror(bridge, vehicle, contact, irr, curvature),
            vehicle.mass.astype(float), K.indptr.astype(np.int64), K.indices.astype(np.int64), K.data.astype(float), C.indptr.astype(np.int64), C.indices.astype(np.int64), C.data.astype(float), np.asarray(gravity, dtype=float),
            vehicle.wheelset_offsets.astype(float), np.ascontiguousarray(vehicle.wheelset_dofs, dtype=np.int64), vehicle.b0.astype(float), vehicle.r0.astype(float),
            c.e, c.gamma, c.radius, float(c.y0), float(c.dy), c.c_h, c.k11, c.k22, c.k23, c.k33, float(c.mu), curvature,
            irr, float(irregularities.x0), float(irregularities.dx), bool(rigid), *_derivatives(irregularities, rigid),
            float(speed), x_front0, dt, n_steps, stride,
            point_v, point_l, channels[0], channels[1],
            np.zeros(bridge.omega.size), np.zeros(bridge.omega.size), u, ud,
        )  # fmt: skip
    return _result(out, vehicle, contact, speed, x_front0, Q0, dt, u)


def _check_rigid(vehicle: Vehicle3D, curve: Curve | None, track) -> None:
    if np.any(vehicle.wheelset_dofs[:, [0, 2, 3]] >= 0):
        raise TTBI3DError("rigid contact holds wheelsets without lateral, roll and yaw freedoms only")
    if track is not None or (curve is not None and curve.curvature != 0.0):
        raise TTBI3DError("rigid contact is available on rigid rails and straight track only")


def _derivatives(irregularities: RailIrregularities, rigid: bool) -> tuple[np.ndarray, np.ndarray]:
    """The irregularities' first and second x-derivatives (4, n) for rigid contact, from the
    cubic spline through the samples; placeholders the kernel does not read otherwise."""
    if not rigid:
        return np.zeros((4, 2)), np.zeros((4, 2))
    rows = irregularities.arrays()
    if rows.shape[1] < 2:
        return np.zeros_like(rows), np.zeros_like(rows)
    x = irregularities.x0 + irregularities.dx * np.arange(rows.shape[1])
    spline = scipy.interpolate.CubicSpline(x, rows, axis=1)
    return np.ascontiguousarray(spline(x, 1)), np.ascontiguousarray(spline(x, 2))


def _result(out, vehicle, contact, speed, x_front0, Q0, dt, u) -> Crossing3DResult:
    """The kernel's output as the result, CrossingNotCompleted where it left the model's range."""
    c = contact
    time, Q, Y, offset, dv, av, dl, al, ch, flange, lift = out
    if not all(np.all(np.isfinite(a)) for a in (Q, Y, offset, dv, av, dl, al, ch)):
        raise CrossingNotCompleted(f"the integration diverged at {3.6 * speed:.0f} km/h (a result is not a finite number, time step {dt:.3g} s)")
    edge = min(abs(c.y0), abs(c.y0 + c.dy * (c.e.shape[-1] - 1)))
    if np.max(np.abs(offset), initial=0.0) > edge:
        raise CrossingNotCompleted(
            f"a wheelset moved {1e3 * np.max(np.abs(offset)):.1f} mm from the track centre at {3.6 * speed:.0f} km/h, beyond the "
            f"wheel-rail contact table ({1e3 * edge:.1f} mm): a derailment in the model, or hunting beyond its range"
        )
    n_vertical = len(vehicle.vertical_channels)
    return Crossing3DResult(
        time, float(speed), x_front0, Q, Y, Q0, offset, dv, av, dl, al, ch[:n_vertical], ch[n_vertical:], flange, lift, dt, u
    )


def _crossing_on_track(bridge, vehicle, contact, speed, points, irregularities, approach, time_step, out_every, duration, u, ud, Q0, gravity, curvature, model, reseat, moving_start) -> Crossing3DResult:
    """crossing3d on the two-rail track (`track3d`): the track, its static deflection, the start
    state on it, the step, the compiled kernel `_track_kernel3d.integrate3d_track`."""
    from eurocheck.ttbi import _track_kernel3d, track3d, track3d_start

    x_front0 = -approach
    route = 2 * approach + bridge.deck_length + vehicle.length
    run_length = route if duration is None else max(route, speed * duration)  # a longer `duration` must not run off the rails' end
    track = track3d.track_3d(model, x_front0 - vehicle.length - track3d.TRACK_MARGIN, x_front0 + run_length + track3d.TRACK_MARGIN, bridge.deck_length)
    wheel_x = x_front0 - vehicle.wheelset_offsets
    try:
        u, w, theta = track3d_start.start_on_track(vehicle, contact, track, wheel_x, np.asarray(gravity, dtype=float), u, speed, curvature, reseat, moving_start)
    except (TTBI3DError, np.linalg.LinAlgError) as exc:
        if curvature == 0.0:
            raise
        raise CrossingNotCompleted(f"no steady curving state on the two-rail track at {3.6 * speed:.0f} km/h: {exc}") from exc  # as states3d.curving_start
    dt = time_step if time_step is not None else min(time_step_3d(vehicle, contact, speed, Q0), track3d.track_time_step_3d(track, contact, vehicle, Q0, speed))
    n_steps = int(np.ceil((route / speed if duration is None else duration) / dt))
    stride = out_every if out_every is not None else max(1, int(np.floor(1.0 / (2000.0 * dt))))
    if irregularities is None:
        irregularities = RailIrregularities(-approach - 1.0, 1.0, *np.zeros((4, 4)))
    K, C = vehicle.stiffness.tocsr(), vehicle.damping.tocsr()
    channels = _channels(tuple(vehicle.vertical_channels) + tuple(vehicle.lateral_channels))
    point_v = 0.5 * (_point_shapes(bridge, points, 0) + _point_shapes(bridge, points, 1))
    point_l = 0.5 * (_point_shapes(bridge, points, 2) + _point_shapes(bridge, points, 3))
    propagator = _kernel.modal_propagator(bridge.omega, bridge.zeta, dt)
    c = contact
    irr = irregularities.arrays()
    start_rate = lambda: -speed * theta if moving_start else np.zeros_like(w)  # noqa: E731
    lateral_rails = track3d.lateral_rails_move(track, bridge, vehicle, contact, curvature, w, start_rate(), theta)
    mirrored = not lateral_rails and sides_mirror(bridge, vehicle, contact, irr, curvature)
    if mirrored:
        w, theta = track3d.mirrored_seats(track, w), track3d.mirrored_seats(track, theta)
    wd = start_rate()
    with deferred_interrupts():  # a Ctrl-C inside compiled code can crash the process
        out = _track_kernel3d.integrate3d_track(
            bridge.omega, bridge.zeta, propagator, float(bridge.deck_length), bool(bridge.lateral), lateral_rails, mirrored,
            vehicle.mass.astype(float), K.indptr.astype(np.int64), K.indices.astype(np.int64), K.data.astype(float), C.indptr.astype(np.int64), C.indices.astype(np.int64), C.data.astype(float), np.asarray(gravity, dtype=float),
            vehicle.wheelset_offsets.astype(float), np.ascontiguousarray(vehicle.wheelset_dofs, dtype=np.int64), vehicle.b0.astype(float), vehicle.r0.astype(float),
            c.e, c.gamma, c.radius, float(c.y0), float(c.dy), c.c_h, c.k11, c.k22, c.k23, c.k33, float(c.mu), curvature,
            irr, float(irregularities.x0), float(irregularities.dx),
            float(speed), x_front0, dt, n_steps, stride,
            point_v, point_l, channels[0], channels[1],
            *track3d.kernel_arguments(track, bridge),
            np.zeros(bridge.omega.size), np.zeros(bridge.omega.size), u, np.array(ud, dtype=float), w, wd, theta,
        )  # fmt: skip
    return _result(out, vehicle, contact, speed, x_front0, Q0, dt, u)
