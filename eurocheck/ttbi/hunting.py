"""The linear critical speed (hunting) of each 3D vehicle train on straight track, for the report.

A check of the vehicle model rather than of the bridge: where the train's vehicles hunt within the
analysed speeds, the lateral maxima of the crossing (Nadal, guiding forces, the instability rms) are
those of the vehicle's own self-excited oscillation, not of the bridge's response. The linearised
lateral model of eurocheck.wheel_rail.vehicle_stability is used with the run's wheel-rail pair
linearised by its equivalent conicity at EQUIVALENT_CONICITY_AMPLITUDE.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from eurocheck.wheel_rail import vehicle_stability
from eurocheck.wheel_rail.geometry import contact_table
from eurocheck.wheel_rail.wheelset import StabilityError

#: Lateral amplitude of the equivalent conicity [m] [assumed: the 3 mm at which EN 15302 values are
#: usually quoted and EN 14363 classifies the wheel-rail pair, verify].
EQUIVALENT_CONICITY_AMPLITUDE = 3.0e-3
#: The searched speeds, as fractions of the highest analysed speed [-]: from well below the range to
#: half as fast again (EN 14363 tests stability up to 1.1 x the admissible speed [verify]).
SEARCH_RANGE = (0.25, 1.5)
#: Speeds sampled before Brent's method refines the boundary (each costs one eigenvalue problem of
#: the whole train's lateral model: HSLM-A3, 221 DOFs, about 0.3 s).
SEARCH_SAMPLES = 16
#: A critical speed below this multiple of the highest analysed speed is named in the notes [-]
#: (EN 14363's 1.1 x v_adm test margin [verify]).
MARGIN = 1.1
#: Lateral shifts of the contact table the linearisation reads [m].
_SHIFTS = np.linspace(-0.01, 0.01, 201)


@dataclass(frozen=True)
class HuntingSpeed:
    """finding: "boundary" (speed [m/s] and frequency [Hz] where the least damped lateral mode turns
    unstable, the body with the largest share of its kinetic energy), "stable" (no boundary in
    `searched` [m/s]), "unstable" (already unstable at its lower end) or "not evaluated" (the pair
    could not be linearised: `reason`); conicity [-] at amplitude [m]."""

    train: str
    finding: str
    speed: float | None
    frequency: float | None
    dominant_body: str
    conicity: float
    amplitude: float
    searched: tuple[float, float]
    reason: str = ""


def hunting_speed(train, wheel, rail, track, highest_speed: float) -> HuntingSpeed:
    """The linear critical speed of `train` (a 3D VehicleTrain) with the wheel and rail profiles
    (eurocheck.wheel_rail.profiles) on `track` (gauge, inclination, back-to-back), searched over
    SEARCH_RANGE x highest_speed [m/s]."""
    table = contact_table(wheel, rail, track, _SHIFTS)
    amplitude = EQUIVALENT_CONICITY_AMPLITUDE
    low, high = (f * highest_speed for f in SEARCH_RANGE)
    conicity = float(table.equivalent_conicity(amplitude))
    found = dict(train=train.name, conicity=conicity, amplitude=amplitude, searched=(low, high))
    try:
        model = vehicle_stability.stability_model(train, lambda W: vehicle_stability.table_contact(table, W, amplitude))
    except ValueError as exc:  # e.g. a tread whose Hertz curvatures are not convex at the centred position
        return HuntingSpeed(finding="not evaluated", speed=None, frequency=None, dominant_body="", reason=f"the wheel-rail pair cannot be linearised at the centred wheelset: {exc}", **found)
    if vehicle_stability.largest_real_part(model, low) > 0.0:
        return HuntingSpeed(finding="unstable", speed=None, frequency=None, dominant_body="", **found)
    try:
        critical = vehicle_stability.critical_speed(model, low, high, SEARCH_SAMPLES)
    except StabilityError:  # no boundary between low and high
        return HuntingSpeed(finding="stable", speed=None, frequency=None, dominant_body="", **found)
    return HuntingSpeed(finding="boundary", speed=critical.speed, frequency=critical.frequency, dominant_body=critical.dominant_body, **found)


def hunting_note(h: HuntingSpeed, highest_speed: float) -> str:
    """A note where the vehicle model hunts within MARGIN x the highest analysed speed, else ""."""
    if h.finding == "not evaluated":
        return f"{h.train}: the vehicle model's linear critical speed was not searched: {h.reason}"
    if h.finding == "unstable":
        return (
            f"{h.train}: the vehicle model is unstable (hunting) on straight track already at {3.6 * h.searched[0]:.0f} km/h "
            f"(equivalent conicity {h.conicity:.3f} at {1e3 * h.amplitude:g} mm): the lateral results show the vehicle's own oscillation, not the bridge's"
        )
    if h.finding == "boundary" and h.speed < MARGIN * highest_speed:
        return (
            f"{h.train}: the vehicle model's linear critical speed on straight track is {3.6 * h.speed:.0f} km/h ({h.frequency:.2f} Hz, {h.dominant_body}; "
            f"equivalent conicity {h.conicity:.3f} at {1e3 * h.amplitude:g} mm), below {MARGIN:g} x the highest analysed speed "
            f"{3.6 * highest_speed:.0f} km/h: lateral results near and above it show the vehicle's own hunting, not the bridge's"
        )
    return ""


def case_hunting_speeds(case) -> tuple[HuntingSpeed, ...]:
    """hunting_speed of every vehicle train of a 3D case with its wheel-rail pair, searched against
    the case's highest analysed speed; () unless ttbi.critical_speed asks for it."""
    from eurocheck.ttbi.model3d import rail_profile, wheel_profile, wheel_radius

    if case.method != "ttbi" or case.ttbi.model != "3d" or not case.ttbi.critical_speed:
        return ()
    spec = case.wheel_rail
    return tuple(hunting_speed(v, wheel_profile(spec, wheel_radius(v)), rail_profile(spec), spec.track, case.speed_max) for v in case.vehicles)
