"""One 3D crossing reduced to its maxima: wheel forces, running safety, carbody, wheelsets, deck.

Processing (as eurocheck.ttbi.processing for the vertical-plane crossing, whose CrossingMaxima
fields `Crossing3DMaxima` repeats under the same names, so that a sweep can take either):
- Q and Y per wheel low-passed at 20 Hz, 4th order (processing.low_pass; EN 14363 as D5.1 uses it)
  before any maximum or quotient; the running-safety maxima (running_safety.running_safety) while
  the wheel (or wheelset) is on the deck, the governing wheel named by wheelset and side.
- Carbody accelerations, vertical AND lateral, band-passed 0.4-4 Hz (processing.band_pass), the
  band D5.1 (seed 002, section 5.3) applies to the vertical comfort channel citing EN 14363. D5.1
  gives no lateral band; the same band is used laterally [assumed: EN 12299's lateral comfort
  weighting W_d also peaks between 0.5 and 2 Hz]. Maxima while the pivot is above the deck.
- Deck displacements and accelerations (vertical, lateral: the mean of the two rails' shapes at
  each output point), whole passage, unfiltered, as processing.maxima.
- Wheelset lateral offsets (from the track centre) and flange-contact and lift-off steps while on
  the deck and elsewhere; minimum unfiltered wheel force on the deck.
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass

import numpy as np

from eurocheck.ttbi.crossing3d import Crossing3DResult, crossing3d, time_step_3d
from eurocheck.ttbi.errors3d import CrossingNotCompleted
from eurocheck.ttbi.model3d import Setup3D
from eurocheck.ttbi.processing import COMFORT_BAND, band_pass, low_pass
from eurocheck.ttbi.running_safety import Governing, RunningSafety, largest_while, nadal_quotient, running_safety

SIDES = ("left", "right")
#: The RunningSafety fields in order, and whether each is per wheel (else per wheelset).
SAFETY_QUANTITIES = (
    ("nadal", True), ("unloading", True), ("guiding_force_sum", False), ("instability_rms", False), ("overturning", False), ("derailment", True),
)  # fmt: skip
#: Band of the lateral carbody acceleration [Hz] (module docstring: D5.1's vertical band, [assumed] laterally).
LATERAL_CARBODY_BAND = COMFORT_BAND
#: A second contact point steeper than this is a flange contact [rad] [assumed: between the
#: gauge-corner angles of S1002/60E1 (about 14-23 deg) and flank angles (60-70 deg)].
FLANGE_CONTACT_ANGLE = np.radians(45.0)


@dataclass(frozen=True)
class GoverningWheel:
    """Where a running-safety maximum occurred: wheel index (2 j + side), wheelset j, side, the
    wheelset's body name, its position on the deck [m] and the time [s]."""

    quantity: str
    value: float
    wheel: int
    wheelset: int
    side: str  # "left", "right" or "" for a wheelset quantity
    name: str
    position: float
    time: float


@dataclass(frozen=True)
class Crossing3DMaxima:
    """Maxima of one 3D crossing (one train, speed and realisation). Units: [N], [m], [m/s2], [-]."""

    # the fields of processing.CrossingMaxima, same meaning
    deck_acceleration: np.ndarray  # vertical, per output point, whole passage [m/s2]
    deck_displacement: np.ndarray  # vertical, per output point [m]
    wheel_unloading: float  # max over the wheels of 1 - Q_filtered / Q0 while on the deck [-]
    unloading_wheel: int
    unloading_position: float  # [m]
    carbody_acceleration: float  # vertical, band-passed, while the pivot is above the deck [m/s2]
    min_wheel_force: float  # unfiltered, while on the deck [N]
    lift_off: bool
    lift_off_elsewhere: bool
    first_lift_off: tuple[int, float, float] | None  # (wheel, position [m], time [s])
    # the 3D additions
    deck_lateral_acceleration: np.ndarray  # per output point [m/s2]
    deck_lateral_displacement: np.ndarray  # per output point [m]
    carbody_lateral_acceleration: float  # band-passed (LATERAL_CARBODY_BAND), above the deck [m/s2]
    wheel_Q_max: np.ndarray  # per wheel, 20 Hz, on the deck [N]
    wheel_Q_min: np.ndarray
    wheel_Y_max: np.ndarray  # per wheel, max |Y| 20 Hz, on the deck [N]
    wheelset_lateral_max: np.ndarray  # per wheelset, max |offset from the track centre| on the deck [m]
    flange_contact_steps: np.ndarray  # per wheel, whole run (kernel count)
    flange_contact: bool  # any flange contact on the deck (from the sampled flange flag, see _flange_on_deck)
    safety: RunningSafety
    governing: tuple[GoverningWheel, ...]  # one per RunningSafety field, same order

    def governing_wheel(self, quantity: str) -> GoverningWheel:
        return next(g for g in self.governing if g.quantity == quantity)


def wheel_positions(result: Crossing3DResult, setup: Setup3D) -> np.ndarray:
    """(n_wheels, n_t) position of each wheel along the track from the deck's start [m]."""
    per_set = result.x_front0 + result.speed * result.time[None, :] - setup.vehicle.wheelset_offsets[:, None]
    return np.repeat(per_set, 2, axis=0)


def _above_deck(positions: np.ndarray, deck_length: float) -> np.ndarray:
    return (positions >= 0.0) & (positions <= deck_length)


def _carbody_maximum(channels: np.ndarray, dt: float, band, above: np.ndarray) -> float:
    if channels.size == 0:
        return 0.0
    filtered = band_pass(channels, dt, band)
    return float(np.max(np.abs(np.where(above, filtered, 0.0))))


def _first_lift_off(Q: np.ndarray, positions: np.ndarray, time: np.ndarray) -> tuple[int, float, float] | None:
    off = Q <= 0.0
    if not off.any():
        return None
    k = int(np.argmax(off.any(axis=0)))
    w = int(np.argmax(off[:, k]))
    return w, float(positions[w, k]), float(time[k])


def _governing(setup: Setup3D, safety: RunningSafety, positions: np.ndarray, dt: float) -> tuple[GoverningWheel, ...]:
    """Each RunningSafety maximum with its wheel named (wheel quantities index wheels, the others wheelsets)."""
    out = []
    for quantity, per_wheel in SAFETY_QUANTITIES:
        g: Governing = getattr(safety, quantity)
        if g.wheel < 0:
            out.append(GoverningWheel(quantity, g.value, -1, -1, "", "", float("nan"), g.time))
            continue
        wheel = g.wheel if per_wheel else 2 * g.wheel
        k = min(int(round(g.time / dt)), positions.shape[1] - 1)
        side = SIDES[wheel % 2] if per_wheel else ""
        out.append(GoverningWheel(quantity, g.value, wheel, wheel // 2, side, setup.wheelset_names[wheel // 2], float(positions[wheel, k]), g.time))
    return tuple(out)


def maxima_3d(result: Crossing3DResult, setup: Setup3D) -> Crossing3DMaxima:
    """The maxima of a 3D crossing of `setup` (module docstring)."""
    dt = float(result.time[1] - result.time[0])
    length = setup.bridge.deck_length
    Q, Y = low_pass(result.Q, dt), low_pass(result.Y, dt)
    positions = wheel_positions(result, setup)
    on_deck = _above_deck(positions, length)
    safety = running_safety(Y, Q, result.static_Q, dt, result.speed, on_deck)
    unloading = np.where(on_deck, 1.0 - Q / result.static_Q[:, None], -np.inf)
    w, k = np.unravel_index(np.argmax(unloading), unloading.shape)
    above = _above_deck(result.x_front0 + result.speed * result.time[None, :] - setup.pivot_offsets[:, None], length)
    sets_on_deck = on_deck[0::2]
    return Crossing3DMaxima(
        deck_acceleration=np.abs(result.deck_vertical_acceleration).max(axis=1),
        deck_displacement=np.abs(result.deck_vertical).max(axis=1),
        wheel_unloading=float(unloading[w, k]),
        unloading_wheel=int(w),
        unloading_position=float(positions[w, k]),
        carbody_acceleration=_carbody_maximum(result.carbody_vertical, dt, COMFORT_BAND, above),
        min_wheel_force=float(np.where(on_deck, result.Q, np.inf).min()),
        lift_off=bool(np.any(on_deck & (result.Q <= 0.0))),
        lift_off_elsewhere=bool(np.any(~on_deck & (result.Q <= 0.0))),
        first_lift_off=_first_lift_off(result.Q, positions, result.time),
        deck_lateral_acceleration=np.abs(result.deck_lateral_acceleration).max(axis=1),
        deck_lateral_displacement=np.abs(result.deck_lateral).max(axis=1),
        carbody_lateral_acceleration=_carbody_maximum(result.carbody_lateral, dt, LATERAL_CARBODY_BAND, above[: len(result.carbody_lateral)]),
        wheel_Q_max=np.where(on_deck, Q, -np.inf).max(axis=1),
        wheel_Q_min=np.where(on_deck, Q, np.inf).min(axis=1),
        wheel_Y_max=np.where(on_deck, np.abs(Y), 0.0).max(axis=1),
        wheelset_lateral_max=np.where(sets_on_deck, np.abs(result.wheelset_offset), 0.0).max(axis=1),
        flange_contact_steps=np.asarray(result.flange_steps),
        flange_contact=_flange_on_deck(result, setup, positions, on_deck),
        safety=safety,
        governing=_governing(setup, safety, positions, dt),
    )


def _flange_on_deck(result: Crossing3DResult, setup: Setup3D, positions: np.ndarray, on_deck: np.ndarray) -> bool:
    """Flange contact on the deck, from the samples: at the wheel's offset from its rail (the
    wheelset's offset from the track centre plus the centre's position less the rail's) the second point is at least as close as the tread
    (gap <= 0) and steeper than FLANGE_CONTACT_ANGLE. The kernel's flange_steps count every
    second-point contact over the whole run, the gauge-corner point of S1002/60E1 included."""
    c = setup.contact
    if c.e.shape[1] < 2:
        return False
    grid = c.y0 + c.dy * np.arange(c.e.shape[2])
    offsets = np.repeat(result.wheelset_offset, 2, axis=0)
    closed = np.zeros(on_deck.shape, dtype=bool)
    # the wheelset's offset is from the track centre (the mean of its rails' lateral positions):
    # from its own rail it is offset + (y_left + y_right) / 2 - y_side
    centre = 0.5 * (_rail_alignment(setup, positions[0::2], 0) + _rail_alignment(setup, positions[0::2], 1))
    for side in (0, 1):
        u = offsets[side::2] + centre - _rail_alignment(setup, positions[side::2], side)
        steep = np.abs(np.nan_to_num(c.gamma[side, 1])) >= FLANGE_CONTACT_ANGLE
        gap = np.where(steep, np.nan_to_num(c.e[side, 0] - c.e[side, 1], nan=np.inf), np.inf)
        i = np.clip(np.rint((u - c.y0) / c.dy).astype(int), 0, grid.size - 1)
        closed[side::2] = gap[i] <= 0.0
    return bool(np.any(closed & on_deck))


def _rail_alignment(setup: Setup3D, positions: np.ndarray, side: int) -> np.ndarray:
    irr = setup.irregularities
    if irr is None:
        return np.zeros_like(positions)
    y = irr.y_left if side == 0 else irr.y_right
    return np.interp(positions, irr.x0 + irr.dx * np.arange(y.size), y, left=0.0, right=0.0)


def crossing_maxima_3d(setup: Setup3D, speed: float, time_step: float | None = None) -> tuple[Crossing3DResult, Crossing3DMaxima]:
    """One 3D crossing of `setup` at `speed` [m/s] and its maxima: a pure function of its arguments."""
    s = setup
    result = crossing3d(s.bridge, s.vehicle, s.contact, float(speed), s.points, s.irregularities, approach=s.approach, time_step=time_step, curve=s.curve, track=s.track)
    return result, maxima_3d(result, setup)


@dataclass(frozen=True)
class WheelHistory:
    """One wheel's 20 Hz low-passed forces through a crossing (the report's running-safety plot):
    wheel index (2 j + side) and its name, time from the wheel's arrival on the deck [s], Y/Q [-],
    Y and Q [N], the time it leaves the deck [s]."""

    wheel: int
    label: str
    time: np.ndarray
    nadal: np.ndarray
    Y: np.ndarray
    Q: np.ndarray
    deck_exit: float


def nadal_wheel_history(view, deck_length: float) -> WheelHistory | None:
    """The history of the wheel with the largest Y/Q on the deck in the vertical view of a 3D
    crossing (`vertical_view`), filtered as maxima_3d filters it; None for a vertical-plane
    crossing or one without a Y/Q on the deck."""
    if view.lateral_wheel_forces is None or view.time.size < 2:
        return None
    dt = float(view.time[1] - view.time[0])
    Q, Y = low_pass(view.wheel_forces, dt), low_pass(view.lateral_wheel_forces, dt)
    positions = view.x_front0 + view.speed * view.time[None, :] - view.wheel_offsets[:, None]
    ratio = nadal_quotient(Y, Q)
    wheel = largest_while(ratio, _above_deck(positions, deck_length), dt).wheel
    if wheel < 0:
        return None
    arrival = (view.wheel_offsets[wheel] - view.x_front0) / view.speed
    label = f"wheel {wheel + 1} (wheelset {wheel // 2 + 1}, {SIDES[wheel % 2]})"
    return WheelHistory(wheel, label, view.time - arrival, ratio[wheel], Y[wheel], Q[wheel], deck_length / view.speed)


def vertical_view(result: Crossing3DResult, setup: Setup3D):
    """The 3D crossing as the vertical-plane CrossingResult the sweep, histories and notes read:
    every wheel (two per wheelset, left then right) with its vertical force Q (and its lateral
    force Y, for the report's running-safety history), the deck's vertical response, the vertical
    carbody channels."""
    from eurocheck.ttbi.simulate import CrossingResult

    offsets = np.repeat(setup.vehicle.wheelset_offsets, 2)
    return CrossingResult(
        time=result.time, speed=result.speed, x_front0=result.x_front0, wheel_forces=result.Q, static_wheel_loads=result.static_Q,
        deck_displacement=result.deck_vertical, deck_acceleration=result.deck_vertical_acceleration, carbody_acceleration=result.carbody_vertical,
        lift_off_steps=result.lift_off_steps, time_step=result.time_step, wheel_offsets=offsets, pivot_offsets=setup.pivot_offsets,
        lateral_wheel_forces=result.Y,
    )  # fmt: skip


def crossing_outcome_3d(setup: Setup3D, speed: float, profiles):
    """One 3D crossing over the realisation `profiles` (RailProfiles or None) as the sweep's
    CrossingOutcome: the vertical view of the result (`vertical_view`) and the 3D maxima."""
    from eurocheck.ttbi.model3d import with_irregularities
    from eurocheck.ttbi.sweep import CrossingOutcome, unloaded_deck

    setup = with_irregularities(setup, profiles)
    try:
        result, found = crossing_maxima_3d(setup, speed)
    except CrossingNotCompleted as exc:  # recorded with the crossings that gave no deck response
        return CrossingOutcome(_no_result(setup, speed), f"the 3D crossing did not complete: {exc}", None, None, None)
    view = dataclasses.replace(vertical_view(result, setup), maxima_3d=found)
    why = unloaded_deck(view, setup.bridge.deck_length, held=not np.any(setup.bridge.coefficients))
    if why:
        return CrossingOutcome(view, why, None, None, None)
    acceleration_time = view.time[np.argmax(np.abs(view.deck_acceleration), axis=1)]
    displacement_time = view.time[np.argmax(np.abs(view.deck_displacement), axis=1)]
    return CrossingOutcome(view, "", found, acceleration_time, displacement_time)


def _no_result(setup: Setup3D, speed: float):
    """The vertical view of a crossing that did not complete: no samples, the step it would take."""
    from eurocheck.ttbi.states3d import static_state_3d, static_wheel_loads
    from eurocheck.ttbi.simulate import CrossingResult

    u = static_state_3d(setup.vehicle, setup.contact)
    Q0 = static_wheel_loads(setup.vehicle, setup.contact, u)
    n_w, empty = 2 * setup.vehicle.wheelset_offsets.size, np.zeros((0, 0))
    return CrossingResult(
        time=np.zeros(0), speed=float(speed), x_front0=-setup.approach, wheel_forces=np.zeros((n_w, 0)), static_wheel_loads=Q0,
        deck_displacement=empty, deck_acceleration=empty, carbody_acceleration=empty, lift_off_steps=np.zeros(n_w, dtype=np.int64),
        time_step=time_step_3d(setup.vehicle, setup.contact, float(speed), Q0), wheel_offsets=np.repeat(setup.vehicle.wheelset_offsets, 2),
        pivot_offsets=setup.pivot_offsets,
    )  # fmt: skip
