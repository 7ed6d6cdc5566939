"""One train crossing a bridge at one speed in the vertical plane, vehicles and bridge coupled
through the wheels.

The vertical-plane model is the 3D model (`crossing3d`) with the lateral, roll and yaw freedoms
absent: the vehicle's bounce and pitch DOFs as they are (`crossing3d.from_vertical`), each wheel a
wheelset of two wheels on flat treads, each with half the Hertz constant (`_flat_treads`), the
profile under both rails, the bridge's centreline shapes under both rails (`vertical_plane_bridge`).
The results are the wheelsets' sums (`_vertical_result`). The bridge enters as its modes (any
eurocheck bridge type: `ModalBridge`); the track model "none" puts the wheels on the deck line
(and on rigid ground before and after the deck), a `TrackModel` runs as the two-rail track whose
lateral rows stay at rest. The wheel-rail contact is Hertzian and one-sided (F = C_H delta^1.5,
zero when the wheel lifts off, which is counted), or rigid (the wheel follows the rail: for
validation). Every vehicle starts on level track in static equilibrium: the irregularity profile
begins where the first wheel stands at the start and fades in over its first `FADE_IN` metres,
so that the start adds no transient and every wheel meets the profile the same distance before
the deck; a track starts at rest under the static wheel loads. The step is this model's own
(`time_step_for`, on a track also `track.stable_time_step`).
"""

from __future__ import annotations

import weakref
from dataclasses import dataclass

import numpy as np

from eurocheck.bridges.modal import ModalBridge
from eurocheck.ttbi.crossing3d import Bridge3D, RailIrregularities, Vehicle3D, crossing3d, flat_contact, from_vertical
from eurocheck.ttbi.errors3d import TTBIError
from eurocheck.ttbi.irregularity import FADE_IN, smoothstep
from eurocheck.ttbi.track import TrackModel, stable_time_step
from eurocheck.ttbi.track import mesh as track_mesh
from eurocheck.ttbi.vehicles import VehicleTrain

#: Hertz constant of a 0.43 m wheel on a UIC60 rail, Zhai's G = 3.86 R^-0.115 1e-8 m/N^(2/3),
#: C_H = G^-1.5 (shared/domain/models.md [public, verify]).
WHEEL_RADIUS = 0.43  # [m]
#: Half the distance of the two wheels' contact points (1.5 m standard gauge): where the
#: vertical-plane model's wheelsets put their two wheels (no lateral or roll freedom reads it).
RAIL_HALF_SPACING = 0.75  # [m]
#: Time step: this fraction of the shortest period of the contact or of the suspensions (the bridge's
#: modes are integrated exactly over each step and set no limit).
STEP_FRACTION = 1.0 / 40.0
MAX_STEP = 5e-4  # [s]


def hertz_constant(R: float) -> float:
    """C_H [N/m^1.5] of a wheel of radius R [m] on the rail.

    Zhai, Wang & Lin (2004): delta = G F^(2/3), G = 3.86 R^-0.115 x 1e-8 m/N^(2/3); C_H = G^-1.5
    (shared/domain/models.md [public, verify]).
    """
    G = 3.86 * R**-0.115 * 1e-8
    return float(G**-1.5)


@dataclass(frozen=True)
class Profile:
    """A vertical irregularity r(x) on a uniform grid [m], positive downwards (a dip)."""

    x0: float
    dx: float
    r: np.ndarray


@dataclass(frozen=True)
class CrossingResult:
    """Samples of one crossing. Forces [N] (n_wheels, n_t), deck (n_points, n_t) [m, m/s2],
    carbody accelerations at the pivots (n_pivots, n_t) [m/s2]."""

    time: np.ndarray
    speed: float
    x_front0: float  # position of the first wheel at t = 0 [m]
    wheel_forces: np.ndarray
    static_wheel_loads: np.ndarray
    deck_displacement: np.ndarray
    deck_acceleration: np.ndarray
    carbody_acceleration: np.ndarray
    lift_off_steps: np.ndarray  # per wheel, steps with the wheel off the rail
    time_step: float
    wheel_offsets: np.ndarray
    pivot_offsets: np.ndarray
    #: the 3D model's lateral wheel forces Y (n_wheels, n_t) [N], right positive on the rail; None
    #: for the vertical-plane model (eurocheck.ttbi.outcome3d.vertical_view)
    lateral_wheel_forces: np.ndarray | None = None
    #: the 3D crossing's own maxima (eurocheck.ttbi.outcome3d.Crossing3DMaxima), kept with its view
    #: so that the halving check compares against them instead of running the crossing again
    maxima_3d: object | None = None

    def wheel_position(self, wheel: int) -> np.ndarray:
        return self.x_front0 + self.speed * self.time - self.wheel_offsets[wheel]


def time_step_for(bridge: ModalBridge, vehicle: VehicleTrain, rigid: bool) -> float:
    """STEP_FRACTION of the shortest period among the suspensions and the linearised contact of
    the lightest wheel [s]; MAX_STEP at most. The bridge's modes set no limit (exact modal update)."""
    return _time_step(vehicle, rigid)


def crossing_time_step(highest_frequency: float, vehicle: VehicleTrain, rigid: bool, track: TrackModel | None) -> float:
    """The step `crossing` takes, without building the bridge (the cost estimate) [s]:
    `time_step_for`'s rule, and on a track also its stability limit (from a short mesh holding
    deck, approach and plain track). `highest_frequency` [Hz], the bridge's highest retained mode,
    no longer enters (the modes are integrated exactly); kept for the callers."""
    dt = _time_step(vehicle, rigid)
    if track is None:
        return dt
    s = track.spacing
    short = track_mesh(track, -track.approach_length - 3 * s, s + track.approach_length + 3 * s, s)
    k_contact = float(1.5 * hertz_constant(WHEEL_RADIUS) ** (2 / 3) * np.max(vehicle.static_wheel_loads()) ** (1 / 3))
    return min(_time_step(vehicle, False), stable_time_step(short, k_contact))


def _time_step(vehicle: VehicleTrain, rigid: bool) -> float:
    omega = [0.0]
    mass, K, _, Q0 = _vehicle_constants(vehicle)
    wheel_dofs = vehicle.dof_index()[0][list(vehicle.wheels)]
    sprung = np.setdiff1d(np.arange(mass.size), wheel_dofs)
    if sprung.size:
        omega.append(float(np.sqrt(np.max(np.diag(K)[sprung] / mass[sprung]))))
    if not rigid:
        C_H = hertz_constant(WHEEL_RADIUS)
        k_contact = 1.5 * C_H ** (2 / 3) * Q0 ** (1 / 3)  # dF/d(delta) at the static load
        omega.append(float(np.sqrt(np.max((k_contact + np.diag(K)[wheel_dofs]) / mass[wheel_dofs]))))
    highest = max(omega)
    return MAX_STEP if highest <= 0.0 else min(MAX_STEP, STEP_FRACTION * 2 * np.pi / highest)


def static_state(vehicle: VehicleTrain, rigid: bool) -> np.ndarray:
    """Vehicle DOFs in static equilibrium: wheels on the level rigid rail pressed in by the static
    Hertz compression (Q0 / C_H)^(2/3), or on it with rigid contact [m, rad]."""
    mass, K, f, Q0 = _vehicle_constants(vehicle)
    wheel_dofs = vehicle.dof_index()[0][list(vehicle.wheels)]
    free = np.setdiff1d(np.arange(mass.size), wheel_dofs)
    u = np.zeros(mass.size)
    if not rigid:
        u[wheel_dofs] = (np.maximum(Q0, 0.0) / hertz_constant(WHEEL_RADIUS)) ** (2 / 3)
    u[free] = np.linalg.solve(K[np.ix_(free, free)], f[free] - K[np.ix_(free, wheel_dofs)] @ u[wheel_dofs])
    return u


def crossing(
    bridge: ModalBridge,
    vehicle: VehicleTrain,
    speed: float,
    points: np.ndarray,
    profile: Profile | None = None,
    approach: float = 100.0,
    rigid: bool = False,
    time_step: float | None = None,
    out_every: int | None = None,
    track: TrackModel | None = None,
    duration: float | None = None,
) -> CrossingResult:
    """Simulate the train from `approach` metres before the deck (its first wheel) until its last
    wheel is `approach` metres past it; on the layered `track` when given, else with the wheels
    on the deck line."""
    if speed <= 0:
        raise TTBIError("the speed must be positive")
    if track is not None:
        if rigid:
            raise TTBIError("rigid contact is available with track model 'none' only")
        return _crossing_on_track(bridge, vehicle, speed, points, profile, approach, time_step, out_every, track, duration)
    dt = time_step if time_step is not None else time_step_for(bridge, vehicle, rigid)
    u = static_state(vehicle, rigid)
    result = crossing3d(
        vertical_plane_bridge(bridge), _vehicle_3d(vehicle), _flat_treads(), speed, points, _both_rails(profile, -approach),
        approach=approach, time_step=dt, out_every=out_every, duration=duration, initial_state=(u, np.zeros_like(u)), rigid=rigid,
    )  # fmt: skip
    return _vertical_result(result, vehicle)


def _flat_treads():
    """The vertical model's contact as the 3D model's: each wheel a wheelset of two wheels on flat
    treads, each with half the Hertz constant (the same approach gives half the force)."""
    return flat_contact(0.5 * hertz_constant(WHEEL_RADIUS), WHEEL_RADIUS)


def _both_rails(profile: Profile | None, start: float) -> RailIrregularities:
    """The vertical profile under both rails (level track from `start` [m] where None)."""
    if profile is None:
        profile = Profile(start - 1.0, 1.0, np.zeros(4))
    zero = np.zeros_like(profile.r)
    return RailIrregularities(profile.x0, profile.dx, profile.r, profile.r, zero, zero)


def _vertical_result(result, vehicle: VehicleTrain) -> CrossingResult:
    """The 3D crossing of the vertical-plane vehicle as its CrossingResult: each wheelset's two
    wheels summed (and their one lift-off count: they mirror), the static loads the vertical model's."""
    return CrossingResult(
        time=result.time, speed=result.speed, x_front0=result.x_front0, wheel_forces=result.Q[0::2] + result.Q[1::2],
        static_wheel_loads=_vehicle_constants(vehicle)[3], deck_displacement=result.deck_vertical,
        deck_acceleration=result.deck_vertical_acceleration, carbody_acceleration=result.carbody_vertical,
        lift_off_steps=result.lift_off_steps[0::2], time_step=result.time_step, wheel_offsets=vehicle.wheel_offsets,
        pivot_offsets=np.array([at for _, at in vehicle.pivots]),
    )  # fmt: skip


def vertical_plane_bridge(bridge: ModalBridge) -> Bridge3D:
    """The bridge as the vertical-plane model sees it: its centreline shapes under both rails, no
    lateral ones (torsion and lateral modes, where the bridge has them, keep their centreline
    shapes, as one averaged rail meets them)."""
    coefficients = np.ascontiguousarray(bridge.shapes.coefficients.transpose(1, 2, 0))
    rails = np.zeros((4, *coefficients.shape))
    rails[0] = rails[1] = coefficients
    return Bridge3D(bridge.angular_frequencies, bridge.damping_ratios, bridge.shapes.breakpoints, rails, bridge.deck_length, False)


def faded_profile(x: np.ndarray, r: np.ndarray) -> Profile:
    """A profile on the grid x (uniform) with r faded in over its first FADE_IN metres."""
    return Profile(float(x[0]), float(x[1] - x[0]), r * smoothstep((x - x[0]) / FADE_IN))


def _crossing_on_track(bridge, vehicle, speed, points, profile, approach, time_step, out_every, model: TrackModel, duration=None) -> CrossingResult:
    """The crossing on the layered track: the 3D model's two-rail track (`track3d`) under the
    vertical-plane vehicle, its lateral rows at rest, started at rest under the static wheel loads
    (the vertical model's start; `crossing3d`'s track_moving_start), at the vertical model's step:
    its rule and the stability limit of the track (`stable_time_step`, on the same mesh)."""
    if time_step is None:
        from eurocheck.ttbi.track3d import TRACK_MARGIN  # (the track3d mesh's span: the same nodes)

        route = 2 * approach + bridge.deck_length + vehicle.length
        track = track_mesh(model, -approach - vehicle.length - TRACK_MARGIN, -approach + route + TRACK_MARGIN, bridge.deck_length)
        k_contact = float(1.5 * hertz_constant(WHEEL_RADIUS) ** (2 / 3) * np.max(_vehicle_constants(vehicle)[3]) ** (1 / 3))
        time_step = min(time_step_for(bridge, vehicle, False), stable_time_step(track, k_contact))
    result = crossing3d(
        vertical_plane_bridge(bridge), _vehicle_3d(vehicle), _flat_treads(), speed, points, _both_rails(profile, -approach),
        approach=approach, time_step=time_step, out_every=out_every, duration=duration, track=model, track_moving_start=False,
    )  # fmt: skip
    return _vertical_result(result, vehicle)


#: What was computed per vehicle object (`_computed`), by its id: (a weak reference to it,
#: {key: value}); an entry goes when its vehicle does.
_PER_VEHICLE: dict[int, tuple[weakref.ref, dict]] = {}


def _computed(vehicle: VehicleTrain, key, compute):
    """compute() once per vehicle object and key: a sweep's crossings of one vehicle all need the same."""
    held = _PER_VEHICLE.get(id(vehicle))
    if held is None or held[0]() is not vehicle:
        forget = lambda _, k=id(vehicle): _PER_VEHICLE.pop(k, None)  # noqa: E731
        held = _PER_VEHICLE[id(vehicle)] = (weakref.ref(vehicle, forget), {})
    if key not in held[1]:
        held[1][key] = compute()
    return held[1][key]


def _vehicle_constants(vehicle: VehicleTrain) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """The vehicle's mass and stiffness matrices, gravity forces and static wheel loads [SI]:
    copies every time (callers may write into them)."""

    def compute():
        mass, K, _ = vehicle.matrices()
        return mass, K, vehicle.gravity(), vehicle.static_wheel_loads()

    return tuple(np.array(a, copy=True) for a in _computed(vehicle, "constants", compute))


def _vehicle_3d(vehicle: VehicleTrain) -> Vehicle3D:
    """The vehicle as the 3D model's (`crossing3d.from_vertical`), once per vehicle object (crossing3d
    reads its arrays, never writes them)."""
    return _computed(vehicle, "3d", lambda: from_vertical(vehicle, RAIL_HALF_SPACING, WHEEL_RADIUS))
