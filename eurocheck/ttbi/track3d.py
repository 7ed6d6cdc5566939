"""The 3D model's track: two rails, each on its own vertical and lateral fasteners, over a
ballastless slab or on sleepers and ballast (the compiled kernel and its DOFs: `_track_kernel3d`).

From a vertical `TrackModel` (whole-track values: both rails at one support) each rail takes half:
rail mass, vertical bending stiffness EI, the vertical fastener k1, c1 and the lateral fastener
lateral_k1, lateral_c1; its lateral bending is half rail_lateral_bending_stiffness (the presets:
`track.RAIL_60E1_LATERAL_I`, `track.RAIL_60KG_LATERAL_I` [verify]).

Ballastless: under both rails the slab of the vertical model (per support: its mass m2, bending
stiffness, subgrade k2, c2; the approach slabs' changes of `track.mesh`). On the deck the slab
moves with the deck: the fasteners stand on the deck at their rail (the bridge's four rail shapes
at the node) and load it. Off the deck the slab is vertical only: laterally the fasteners stand on
rigid ground [assumed] (D5.1 gives the subgrade's vertical modulus only).

Ballasted: under each rail seat half the sleeper (m2 / 2), half the ballast spring (k2, c2), half
the ballast mass (m3) and half the sub-ballast spring (k3, c3): under symmetric loads the vertical
model's track, and under unequal rail loads a rigid sleeper in bounce and roll (`Track3D`). The
sleeper sways (mass m2) on the ballast's lateral support (ballast_lateral_k, c per sleeper), and
both rails' lateral fasteners stand on it. Off the deck the ground is rigid; on the deck the
sub-ballast springs (the ballast springs where the ballast moves with the deck) stand on the deck
at their rail and the lateral support on the mean of the two rails' lateral shapes, and load it.

The vehicle's start state on the deflected track: `track3d_start`.

Time step (`track_time_step_3d`): STABILITY_FACTOR of the vertical model over a Gershgorin bound
of the highest circular frequency of a rail node (vertical: 48 EI / s^3 + 2 k1 + the wheel's Hertz
stiffness; lateral: 48 EI_z / s^3 + 2 k_l + the Hertz stiffness x sin^2 of the steepest contact
angle) over the rail node's mass, and of a slab, half-sleeper, sleeper-sway and ballast node; and
RAIL_DAMPING_FRACTION of the rail node's m / c for its lateral damping (fastener plus the lateral
creep f22 / V at the static wheel load that the wheel's creepage applies to the rail's velocity),
and of the sleepers' and ballast blocks' (they do not govern with the preset's values).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import scipy.sparse
import scipy.sparse.linalg

from eurocheck.ttbi._track_kernel import thomas_factors
from eurocheck.ttbi._track_kernel3d import (BALLAST_LEFT, BALLAST_RIGHT, BALLASTED_ROWS, R_Y_LEFT, R_Y_RIGHT, R_Z_LEFT, R_Z_RIGHT, SLAB, SLAB_ROWS,
                                            SLEEPER_LATERAL, SLEEPER_LEFT, SLEEPER_RIGHT)  # fmt: skip
from eurocheck.ttbi.errors3d import TTBI3DError
from eurocheck.ttbi.track import STABILITY_FACTOR, TrackMesh, TrackModel, mesh

#: The rail node's lateral damping rate c / m (fastener and lateral creep f22 / V) times the step
#: at most: Zhai's explicit velocity update is stable below 1 (crossing3d.DAMPING_FRACTION keeps 4
#: of margin on the vehicle, 2 here). Tested on the D5.1 25 m bridge, HSLM-A3 at 200 km/h over an
#: alert-limit realisation: the running-safety and deck maxima at rate x step = 0.25, 0.5 and 0.8
#: agree within 0.2 %; at 0.25 the creep of the 35 kg rail node set a step 3.4 x the vertical model's.
RAIL_DAMPING_FRACTION = 0.5

#: Track beyond the extreme wheel positions [m]: the rails' free ends far from every wheel.
TRACK_MARGIN = 20.0


class Track3DError(TTBI3DError):
    """The track cannot be run by the 3D model, or its start state was not found."""


@dataclass(frozen=True)
class Track3D:
    """The two-rail track's arrays over its nodes x0 + j s (per rail where it says so) [SI].

    Ballastless: `slab_mass`, `EI_slab` and the subgrade `k_s`, `c_s` under the slab (whole
    track). Ballasted: the sleeper (`sleeper_mass`, whole; half of it under each rail seat, which
    gives it its bounce mass and, the rail seats 2 b0 = 1.5 m apart, the roll inertia m b0^2 of a
    uniform 2.6 m sleeper, m L^2 / 12, within 0.2 %), the ballast block under each rail seat
    (`ballast_mass`, `k_b`, `c_b`, one rail seat), the sub-ballast `k_s`, `c_s` under each block,
    the sleeper's lateral support `k_bl`, `c_bl` (whole sleeper)."""

    model: TrackModel
    mesh: TrackMesh
    rail_mass: np.ndarray  # per node, one rail [kg]
    EI_vertical: float  # one rail [N m2]
    EI_lateral: float
    k_v: np.ndarray  # per node, one rail [N/m]
    c_v: np.ndarray
    k_l: np.ndarray
    c_l: np.ndarray
    slab_mass: np.ndarray  # per node [kg], 0 on the deck (the slab moves with it) and on ballasted track
    EI_slab: float
    k_s: np.ndarray  # the lowest spring per node [N/m]: subgrade under the slab, or sub-ballast under one rail seat
    c_s: np.ndarray
    sleeper_mass: np.ndarray  # per node, whole sleeper [kg] (ballasted; 0 on slab track)
    ballast_mass: np.ndarray  # per node, one rail seat [kg], 0 where the ballast moves with the deck
    k_b: np.ndarray  # ballast under one rail seat [N/m]
    c_b: np.ndarray
    k_bl: np.ndarray  # sleeper's lateral support, whole sleeper [N/m]
    c_bl: np.ndarray
    rigid_ballast: np.ndarray  # bool per node: the ballast moves with the deck

    @property
    def n(self) -> int:
        return self.mesh.n

    @property
    def x(self) -> np.ndarray:
        return self.mesh.x

    @property
    def ballasted(self) -> bool:
        return self.model.ballasted

    @property
    def rows(self) -> int:
        """Rows of n in the kernel's flat track DOFs (`_track_kernel3d` module docstring)."""
        return BALLASTED_ROWS if self.ballasted else SLAB_ROWS

    def row_masses(self) -> np.ndarray:
        """(rows, n): the mass of each track DOF [kg], 0 where none (moves with the deck)."""
        masses = np.zeros((self.rows, self.n))
        masses[:4] = self.rail_mass
        if self.ballasted:
            masses[SLEEPER_LEFT : SLEEPER_RIGHT + 1] = 0.5 * self.sleeper_mass
            masses[BALLAST_LEFT : BALLAST_RIGHT + 1] = self.ballast_mass
            masses[SLEEPER_LATERAL] = self.sleeper_mass
        else:
            masses[SLAB] = self.slab_mass
        return masses


def check_track_3d(model: TrackModel) -> None:
    """Refuse what the 3D track does not model (Track3DError naming it)."""
    if not model.ballasted and not model.slab_on_deck:
        raise Track3DError(f"track '{model.name}': the 3D model needs the slab moving with the deck")
    if model.rail_lateral_bending_stiffness <= 0.0 or model.lateral_k1 <= 0.0:
        raise Track3DError(f"track '{model.name}': the 3D model needs the rails' lateral bending stiffness and the lateral fastener stiffness")
    if model.ballasted and model.ballast_lateral_k <= 0.0:
        raise Track3DError(f"track '{model.name}': the 3D model needs the ballast's lateral stiffness under the sleepers")


def track_3d(model: TrackModel, start: float, end: float, deck_length: float) -> Track3D:
    """The two-rail track from `start` to `end` [m], supports on the deck ends (`track.mesh`)."""
    check_track_3d(model)
    m = mesh(model, start, end, deck_length)
    half = 0.5
    zero = np.zeros(m.n)
    lateral_k = np.full(m.n, half * model.lateral_k1)
    lateral_c = np.full(m.n, half * model.lateral_c1)
    common = dict(model=model, mesh=m, rail_mass=half * m.m1, EI_vertical=half * model.rail_bending_stiffness, EI_lateral=half * model.rail_lateral_bending_stiffness,
                  k_v=half * m.k1, c_v=half * m.c1, k_l=lateral_k, c_l=lateral_c, rigid_ballast=m.rigid_ballast)  # fmt: skip
    if model.ballasted:
        return Track3D(**common, slab_mass=zero, EI_slab=0.0, k_s=half * m.k3, c_s=half * m.c3, sleeper_mass=m.m2,
                       ballast_mass=np.where(m.rigid_ballast, 0.0, half * m.m3), k_b=half * m.k2, c_b=half * m.c2,
                       k_bl=np.full(m.n, model.ballast_lateral_k), c_bl=np.full(m.n, model.ballast_lateral_c))  # fmt: skip
    return Track3D(**common, slab_mass=np.where(m.rigid_slab, 0.0, m.m2), EI_slab=model.slab_bending_stiffness, k_s=m.k2, c_s=m.c2,
                   sleeper_mass=zero, ballast_mass=zero, k_b=zero, c_b=zero, k_bl=zero, c_bl=zero)  # fmt: skip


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


def _beams(track: Track3D) -> list[tuple[int, float]]:
    """(row, EI) of the track's beams: the four rail rows, and the slab."""
    rails = [(R_Z_LEFT, track.EI_vertical), (R_Z_RIGHT, track.EI_vertical), (R_Y_LEFT, track.EI_lateral), (R_Y_RIGHT, track.EI_lateral)]
    return rails if track.ballasted else [*rails, (SLAB, track.EI_slab)]


def _support_springs(track: Track3D, damping: bool = False) -> list:
    """Triplets of the supports' springs at rest on rigid ground (the deck's nodes too: no wheel is
    near the deck at the start), on the flat DOFs (row r of node j at r n + j); `damping`: of
    their dampers instead."""
    n = track.n
    idx = np.arange(n)

    def row(r):
        return r * n + idx

    v, lateral, lowest = (track.c_v, track.c_l, track.c_s) if damping else (track.k_v, track.k_l, track.k_s)
    if not track.ballasted:
        return [_springs(row(R_Z_LEFT), row(SLAB), v), _springs(row(R_Z_RIGHT), row(SLAB), v), _springs(row(SLAB), None, lowest),
                _springs(row(R_Y_LEFT), None, lateral), _springs(row(R_Y_RIGHT), None, lateral)]  # fmt: skip
    ballast, sway = (track.c_b, track.c_bl) if damping else (track.k_b, track.k_bl)
    loose, rigid = ~track.rigid_ballast, track.rigid_ballast
    parts = [_springs(row(SLEEPER_LATERAL), None, sway)]
    for i in range(2):
        sleeper, block = row(SLEEPER_LEFT + i), row(BALLAST_LEFT + i)
        parts += [_springs(row(R_Z_LEFT + i), sleeper, v), _springs(row(R_Y_LEFT + i), row(SLEEPER_LATERAL), lateral)]
        # ballast that moves with the deck stands on the (rigid) ground here (the deck is at rest)
        parts += [_springs(sleeper[loose], block[loose], ballast[loose]), _springs(block[loose], None, lowest[loose])]
        parts += [_springs(sleeper[rigid], None, ballast[rigid]), (block[rigid], block[rigid], np.full(int(rigid.sum()), 0.0 if damping else 1.0))]
    return parts


def static_track_3d(track: Track3D, wheel_x: np.ndarray, Q: np.ndarray, Y: np.ndarray, speed: float = 0.0,
                    iterations: int = 60, tolerance: float = 1e-10) -> tuple[np.ndarray, np.ndarray]:  # fmt: skip
    """Track DOFs (rows n, the kernel's rows) and their slopes (rows n) under the wheels' forces at
    rest, Q (down) and Y (right) of wheel 2 j + side at wheel_x[j] [m, N], on rigid ground:
    the time integration's stiffness (Hermite elements, their rotations kept as unknowns here: the
    same solution), the supports' springs (`_support_springs`). The slopes of the rows that are not
    beams (sleepers, ballast) are central differences: they set only the moving start's velocity.

    speed V > 0: the deflection carried along at V (in the train's frame w(x - V t): velocity
    -V w', acceleration V^2 w''), each node mass m with the inertia force -m V^2 w'' and the
    supports' dampers with their forces at the velocities -V w' (w', w'' the nodes' central
    differences), by fixed-point iteration until the deflection changes by less than `tolerance`
    x its largest value. The inertia is (V / V_cr)^2 of the stiffness (a few per cent at 390 km/h
    on the D5.1 track); the dampers matter most on the ballasted preset's lateral fasteners
    (c V / k about 0.18 m at 190 km/h). Measured against a run started 30 m earlier at the same
    place (HSLM-A1 power car, 2000 m curve with 112 mm cant deficiency at 190 km/h): the first
    wheelset's guiding force starts 0.1 % off on the D5.1 slab track (0.9 % without the
    dampers), 4.1 % on the ballasted one (6.3 % without); within 1.5 % after 0.1 s on both
    (tests/test_track_3d.py)."""
    n, rows = track.n, track.rows
    beams = _beams(track)
    parts = []
    for k, (row, EI) in enumerate(beams):
        if EI > 0:
            parts.append(_beam_on_springs(track, EI, [row, rows + k]))
        else:
            unused = (rows + k) * n + np.arange(n)
            parts.append((unused, unused, np.ones(n)))
    parts += _support_springs(track)
    f = np.zeros((rows + len(beams)) * n)
    for j, x in enumerate(wheel_x):
        i, weights = _element(track, x)
        for side in range(2):
            for row, load in ((R_Z_LEFT + side, Q[2 * j + side]), (R_Y_LEFT + side, Y[2 * j + side])):
                rotation = rows + row  # the rails are the first four beams
                f[[row * n + i, rotation * n + i, row * n + i + 1, rotation * n + i + 1]] += load * weights
    dampers = _triplet_matrix(_support_springs(track, damping=True), rows * n)
    solution = _moving_solve(_triplet_matrix(parts, f.size), f, track.row_masses().ravel(), dampers, rows, n, track.model.spacing, speed, iterations, tolerance)
    deflection = solution[: rows * n]
    rotation = np.gradient(deflection.reshape(rows, n), track.model.spacing, axis=1).ravel()
    for k, (row, EI) in enumerate(beams):
        if EI > 0:
            rotation[row * n : (row + 1) * n] = solution[(rows + k) * n : (rows + k + 1) * n]
    return deflection, rotation


def _triplet_matrix(parts, size: int):
    """The CSC matrix of the triplets `parts` (duplicates summed)."""
    rows, cols = np.concatenate([p[0] for p in parts]), np.concatenate([p[1] for p in parts])
    return scipy.sparse.csc_matrix((np.concatenate([p[2] for p in parts]), (rows, cols)), shape=(size, size))


def _moving_solve(K, f, masses, dampers, rows, n, spacing, speed, iterations, tolerance):
    """K x = f - m V^2 w'' + C V w' on the `rows` deflection rows w of x (`static_track_3d`)."""
    solve = scipy.sparse.linalg.factorized(K)
    x = solve(f)
    if speed == 0.0:
        return x
    for _ in range(iterations):
        w = x[: rows * n].reshape(rows, n)
        second = np.zeros_like(w)
        second[:, 1:-1] = w[:, 2:] - 2.0 * w[:, 1:-1] + w[:, :-2]
        slope = np.gradient(w, spacing, axis=1).ravel()
        moving = np.zeros(f.size)
        moving[: rows * n] = -masses * speed**2 * second.ravel() / spacing**2 + speed * (dampers @ slope)
        new = solve(f + moving)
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
    f22 = float(np.max(contact.k22)) * N ** (2 / 3)
    rates = [(float(np.max(track.c_l)) + f22 / speed) / m1]
    if track.ballasted:
        half_sleeper = 0.5 * track.sleeper_mass
        omega2.append(float(np.max(2 * (track.k_v + track.k_b) / half_sleeper)))
        omega2.append(float(np.max(2 * (2 * track.k_l + track.k_bl) / track.sleeper_mass)))
        rates.append(float(np.max((2 * track.c_l + track.c_bl) / track.sleeper_mass)))
        rates.append(float(np.max((track.c_v + track.c_b) / half_sleeper)))  # the preset's: 1070 1/s, under the rail's
        loose = track.ballast_mass > 0
        if np.any(loose):
            omega2.append(float(np.max(2 * (track.k_b[loose] + track.k_s[loose]) / track.ballast_mass[loose])))
            rates.append(float(np.max((track.c_b[loose] + track.c_s[loose]) / track.ballast_mass[loose])))
    slab = track.slab_mass > 0
    if np.any(slab):
        omega2.append(float(np.max((48 * track.EI_slab / s**3 + 2 * (2 * track.k_v[slab] + track.k_s[slab])) / track.slab_mass[slab])))
    dt = STABILITY_FACTOR / math.sqrt(max(omega2))
    rate = max(rates)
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


def lateral_rails_move(track: Track3D, bridge, vehicle, contact, curvature: float, w: np.ndarray, wd: np.ndarray, theta: np.ndarray) -> bool:
    """False where no lateral force ever reaches the rails, so that the kernel may leave their
    lateral rows (and the sleepers') at rest: every tabulated contact angle zero (a flat tread:
    Y = N sin 0 - F_t cos 0 = -F_t), no lateral creep force F_t (no creep coefficients, or no
    lateral, roll or yaw freedom of a wheelset to creep with on straight track, which adds no
    spin), no lateral bridge shapes, and those rows at rest at the start. Then the full
    integration keeps them exactly zero too: the same numbers either way, at the cost of the
    vertical rails alone."""
    gamma = contact.gamma[~np.isnan(contact.e)]
    no_creep = not any(np.any(k) for k in (contact.k11, contact.k22, contact.k23, contact.k33))
    nothing_to_creep = bool(np.all(vehicle.wheelset_dofs[:, [0, 2, 3]] < 0)) and curvature == 0.0
    lateral_rows = [R_Y_LEFT, R_Y_RIGHT] + ([SLEEPER_LATERAL] if track.ballasted else [])
    at_rest = all(not np.any(a.reshape(-1, track.n)[lateral_rows]) for a in (w, wd, theta))
    still = not np.any(gamma) and (no_creep or nothing_to_creep) and not bridge.lateral and at_rest
    return not still


def mirrored_seats(track: Track3D, state: np.ndarray) -> np.ndarray:
    """`state` (rows x n) with the left and right rail seats' vertical rows (the rails, and on
    ballast the sleeper halves and ballast blocks) both set to their mean: under loads that
    `crossing3d.sides_mirror` finds equal on both sides the two seats' exact static state is the
    same, and the sparse solve's differ by round-off (about 1e-15 of the deflection). The kernel
    then integrates the left seat alone."""
    pairs = [(R_Z_LEFT, R_Z_RIGHT)] + ([(SLEEPER_LEFT, SLEEPER_RIGHT), (BALLAST_LEFT, BALLAST_RIGHT)] if track.ballasted else [])
    rows = np.array(state, dtype=float).reshape(-1, track.n)
    for left, right in pairs:
        rows[left] = rows[right] = 0.5 * (rows[left] + rows[right])
    return rows.ravel()


def reciprocal(mass: np.ndarray) -> np.ndarray:
    """1 / mass, zero where there is none (the kernel multiplies)."""
    return np.where(mass > 0.0, 1.0 / np.maximum(mass, 1e-300), 0.0)


def support_arguments(track: Track3D) -> tuple:
    """The supports' arguments of the kernel: the ballasted flag, the reciprocal masses of the
    support rows (rows - 4, n) and the support springs (`_track_kernel3d` module docstring)."""
    masses = track.row_masses()[4:]
    return (bool(track.ballasted), np.ascontiguousarray(reciprocal(masses)), float(track.EI_slab), track.k_s, track.c_s,
            track.k_b, track.c_b, track.k_bl, track.c_bl, np.ascontiguousarray(track.rigid_ballast))  # fmt: skip


def kernel_arguments(track: Track3D, bridge) -> tuple:
    """The track's arguments of `_track_kernel3d.integrate3d_track`, x0 .. node_phi."""
    first, shapes = node_shapes(bridge, track)
    return (
        float(track.x[0]), float(track.model.spacing), *thomas_factors(track.n), reciprocal(track.rail_mass), float(track.EI_vertical), float(track.EI_lateral),
        track.k_v, track.c_v, track.k_l, track.c_l, *support_arguments(track),
        np.ascontiguousarray(track.mesh.on_bridge), first, shapes,
    )  # fmt: skip
