"""The 3D crossing assembled from the product's pieces: a VehicleTrain, a ModalBridge, a wheel-rail
pair and one per-rail irregularity realisation, as the inputs `crossing3d.crossing3d` takes.

`setup_3d` returns one frozen `Setup3D` (vehicle, bridge, contact tables, irregularities, output
points, approach, and the names and offsets the outputs are reported by). The contact tables of
a wheel/rail pair cost about 0.4 s: `kernel_contact_tables` caches them by their inputs (the
profiles, the track geometry and the wheel radius; the friction coefficient is applied after).

Geometry shared by vehicle and contact: the tables are built for the track's contact-point
half-spacing b0 (WheelsetTrack.b0) and the wheel profile's nominal radius r0, so the vehicle's
wheelsets take those two values (the kernel_tables docstring asks for the same b0), not the
catalogue's CONTACT_SEMI_SPACING.

Hertz constant, option `hertz`: "profiles" takes each contact point's constant from the profiles'
curvatures (kernel_tables); "vertical" gives each tread point half the vertical-plane model's
constant, hertz_constant(r0) / 2 in effect (simulate.hertz_constant, Zhai), because the vertical model has
one contact per wheelset carrying the whole wheelset load: two treads at the same approach d then
carry 2 x (C_H / 2) d^1.5 = C_H d^1.5, the vertical model's force, once the contact angle and the
spin creep force of the centred tread are divided out (`vertical_tread_constants`; without that
the 1.4 deg S1002/60E1 tread angle alone moved a wheelset force peak of the D5.1 25 m crossing at
390 km/h by 0.4 %, and the spin creep by 0.3 % more). The flange point keeps its own constant.
"""

from __future__ import annotations

import dataclasses
import functools
import math
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from eurocheck.bridges.modal import ModalBridge
from eurocheck.ttbi.crossing3d import Bridge3D, ContactTables, Curve, RailIrregularities, Vehicle3D
from eurocheck.ttbi.rail_irregularity import RailProfiles
from eurocheck.ttbi.irregularity import FADE_IN, placed_measured, smoothstep
from eurocheck.ttbi.simulate import TTBIError, hertz_constant
from eurocheck.ttbi.track import TrackModel
from eurocheck.ttbi.track3d import Track3DError, check_track_3d
from eurocheck.ttbi.vehicles import VehicleTrain
from eurocheck.ttbi.vehicles_3d import crossing_inputs
from eurocheck.wheel_rail.geometry import contact_table
from eurocheck.wheel_rail.kernel_tables import TREAD, KernelContactTables, kernel_tables
from eurocheck.wheel_rail.profiles import Profile, WheelsetTrack, conical_wheel, crown_rail, rail_60e1, read_profile_csv, s1002_wheel

#: Wheelset shifts the contact tables cover [m] and their step: the S1002/60E1 flange closes near
#: 6-7 mm of shift; beyond the grid the kernel extrapolates linearly (the flange keeps rising).
CONTACT_SHIFT_RANGE = 0.012
CONTACT_SHIFT_STEP = 2.5e-4
#: Irregularity grid step [m] (as the vertical sweep's PROFILE_STEP).
IRREGULARITY_STEP = 0.05


class Model3DError(TTBIError):
    """The 3D model could not be assembled from its inputs."""


@dataclass(frozen=True)
class WheelRailSpec:
    """A wheel-rail pair and its track geometry (hashable: it keys the contact-table cache).

    wheel: "S1002", "conical" (conicity [-], flange_angle [rad]) or a CSV path (y, r columns);
    rail: "60E1", "crown" or a CSV path (y, z columns). rail_inclination [rad], gauge [m],
    back_to_back [m]; mu friction coefficient [-]; hertz "profiles" or "vertical" (module docstring).
    """

    wheel: str = "S1002"
    rail: str = "60E1"
    conicity: float = 1.0 / 40.0
    flange_angle: float = math.radians(70.0)
    rail_inclination: float = math.atan(1.0 / 40.0)
    gauge: float = 1.435
    back_to_back: float = 1.360
    mu: float = 0.3
    hertz: str = "profiles"

    @property
    def track(self) -> WheelsetTrack:
        return WheelsetTrack(gauge=self.gauge, rail_inclination=self.rail_inclination, back_to_back=self.back_to_back)


@dataclass(frozen=True)
class Setup3D:
    """Everything one 3D crossing takes but the speed. points: deck output points [m]; approach [m];
    wheelset_names: the wheelset bodies' names, front to back; pivot_offsets: behind the first
    wheelset, one per carbody channel [m]; sigmas: the realisation's measured sigma per component."""

    vehicle: Vehicle3D
    bridge: Bridge3D
    contact: ContactTables
    irregularities: RailIrregularities | None
    points: np.ndarray
    approach: float
    train_name: str
    wheelset_names: tuple[str, ...]
    pivot_offsets: np.ndarray
    sigmas: tuple = ()  # the realisation's ComponentSigma (measured next to target), () for smooth track
    curve: Curve | None = None  # a constant curve with cant over the whole model; None: straight
    #: the two-rail track (a TrackModel run by eurocheck.ttbi.track3d); None: rails rigid on the deck
    track: TrackModel | None = None


def wheel_profile(spec: WheelRailSpec, r0: float) -> Profile:
    """The wheel of `spec` at nominal radius r0 [m]."""
    if spec.wheel == "S1002":
        return s1002_wheel(r0)
    if spec.wheel == "conical":
        return conical_wheel(spec.conicity, r0, spec.flange_angle)
    return read_profile_csv(Path(spec.wheel), "wheel", key="wheel")


def rail_profile(spec: WheelRailSpec) -> Profile:
    if spec.rail == "60E1":
        return rail_60e1()
    if spec.rail == "crown":
        return crown_rail()
    return read_profile_csv(Path(spec.rail), "rail", key="rail")


@functools.lru_cache(maxsize=16)
def kernel_contact_tables(spec: WheelRailSpec, r0: float) -> KernelContactTables:
    """The integrator's contact tables of the pair (cached by spec and r0; mu and hertz do not enter)."""
    wheel, rail, track = wheel_profile(spec, r0), rail_profile(spec), spec.track
    n = int(round(2 * CONTACT_SHIFT_RANGE / CONTACT_SHIFT_STEP)) + 1
    table = contact_table(wheel, rail, track, np.linspace(-CONTACT_SHIFT_RANGE, CONTACT_SHIFT_RANGE, n))
    return kernel_tables(table, wheel, rail, track)


def contact_tables(spec: WheelRailSpec, r0: float) -> ContactTables:
    """ContactTables of the pair with its friction coefficient and Hertz option."""
    fields = kernel_contact_tables(_canonical(spec), float(r0)).kernel_arrays(spec.mu)
    if spec.hertz == "vertical":
        fields["c_h"] = vertical_tread_constants(ContactTables(**fields), r0)
    elif spec.hertz != "profiles":
        raise Model3DError(f"hertz must be 'profiles' or 'vertical', not {spec.hertz!r}")
    return ContactTables(**fields)


def vertical_tread_constants(contact: ContactTables, r0: float) -> np.ndarray:
    """Hertz constants (2, n_points) [N/m^1.5] with each tread's set so that the centred wheel's
    vertical force Q equals half the vertical-plane model's hertz_constant(r0) d^1.5 at the same
    vertical approach d [m] (the flange's unchanged).

    The kernel's tread force is normal to the contact, N = C_H (d cos gamma)^1.5, and at the
    centred wheel (no longitudinal or lateral creepage, spin creepage xi_sp = sin gamma / r0) the
    vertical force is Q = N (cos gamma - s sin gamma), s = k23 sin gamma / r0 x the Shen-Hedrick-
    Elkins factor at eps = s / mu (crossing3d's kernel docstring): both factors are constant, so
    C_H = hertz_constant(r0) / 2 / (cos^1.5 gamma (cos gamma - s sin gamma)) makes Q the
    vertical model's while the wheelset stays centred. A cone-free tread (gamma = 0) gets C_H / 2.
    """
    c_h = np.array(contact.c_h, dtype=float)
    grid = contact.y0 + contact.dy * np.arange(contact.gamma.shape[2])
    for side in (0, 1):
        gamma = abs(float(np.interp(0.0, grid, contact.gamma[side, TREAD])))
        spin = contact.k23[side, TREAD] * math.sin(gamma) / r0
        eps = spin / contact.mu if contact.mu > 0 else 0.0
        saturation = (1.0 - eps / 3.0 + eps**2 / 27.0) if eps <= 3.0 else 1.0 / eps
        vertical = math.cos(gamma) ** 1.5 * (math.cos(gamma) - spin * saturation * math.sin(gamma))
        c_h[side, TREAD] = 0.5 * hertz_constant(r0) / vertical
    return c_h


def _canonical(spec: WheelRailSpec) -> WheelRailSpec:
    """The spec with the fields the tables do not depend on fixed (one cache entry per geometry)."""
    return dataclasses.replace(spec, mu=0.0, hertz="profiles")


def vehicle_3d(train: VehicleTrain, b0: float, r0: float) -> Vehicle3D:
    """The 3D integrator's vehicle of `train`, its wheelsets at the contact tables' b0 and r0 [m]."""
    fields = crossing_inputs(train)
    n = fields["wheelset_offsets"].size
    fields["b0"], fields["r0"] = np.full(n, float(b0)), np.full(n, float(r0))
    return Vehicle3D(**fields)


def wheel_radius(train: VehicleTrain) -> float:
    """The train's nominal wheel radius [m] (crossing_inputs' r0; one value for the whole train)."""
    r0 = crossing_inputs(train)["r0"]
    if np.ptp(r0) > 1e-9:
        raise Model3DError(f"{train.name}: wheel radii differ between wheelsets; one contact table serves one radius")
    return float(r0[0])


def route_end(bridge: ModalBridge, train: VehicleTrain, approach: float) -> float:
    """How far the first wheelset travels past the deck's start [m] (the irregularities must reach it)."""
    return bridge.deck_length + approach + float(np.max(train.wheel_offsets)) + 1.0


def rail_irregularities(profiles: RailProfiles | None, start: float) -> RailIrregularities | None:
    """The realisation as the integrator's per-rail arrays, faded in over FADE_IN metres from
    `start` [m] (where the first wheelset stands at rest), zero before; None: smooth track."""
    if profiles is None:
        return None
    x = np.asarray(profiles.x, dtype=float)
    if not (x[0] <= start and np.allclose(np.diff(x), x[1] - x[0])):
        raise Model3DError("the irregularities need a uniform grid that starts at or before the first wheelset")
    fade = smoothstep((x - start) / FADE_IN)
    rails = [fade * np.asarray(r, dtype=float) for r in (profiles.z_left, profiles.z_right, profiles.y_left, profiles.y_right)]
    return RailIrregularities(float(x[0]), float(x[1] - x[0]), *rails)


def irregularity_grid(bridge: ModalBridge, train: VehicleTrain, approach: float) -> np.ndarray:
    """The grid [m] a realisation for this crossing is generated on (rail_irregularity.rail_profiles)."""
    return np.arange(-approach, route_end(bridge, train, approach) + IRREGULARITY_STEP, IRREGULARITY_STEP)


def curve_of(ttbi) -> Curve | None:
    """The curve of a resolved [ttbi] table (schema.TTBI): curve_radius signed by curve_direction
    (positive to the right, Curve's convention), cant 0 where none is given; None: straight."""
    if ttbi is None or ttbi.curve_radius is None:
        return None
    sign = 1.0 if ttbi.curve_direction == "right" else -1.0
    return Curve(sign * float(ttbi.curve_radius), float(ttbi.cant or 0.0))


def setup_3d(train: VehicleTrain, bridge: ModalBridge, spec: WheelRailSpec, profiles: RailProfiles | None, points, approach: float = 100.0,
             curve: Curve | None = None, track: TrackModel | None = None) -> Setup3D:  # fmt: skip
    """The 3D crossing's inputs: see the module docstring. `curve`: a constant curve with cant
    over the whole model (crossing3d.Curve; its cant below the rail-centre distance 2 b0).
    `track`: a TrackModel run as the two-rail track (track3d; refused where it lacks a value), None
    for rails rigid on the deck."""
    r0 = wheel_radius(train)
    contact = contact_tables(spec, r0)
    b0 = kernel_contact_tables(_canonical(spec), r0).b0
    if curve is not None and not 0.0 <= curve.cant < 2.0 * b0:
        raise Model3DError(f"the cant {1e3 * curve.cant:.4g} mm must lie below the rail-centre distance 2 b0 = {2e3 * b0:.4g} mm")
    if track is not None:
        try:
            check_track_3d(track)
        except Track3DError as exc:
            raise Model3DError(str(exc)) from exc
    names = tuple(train.bodies[w].name for w in train.wheels)
    return Setup3D(
        vehicle_3d(train, b0, r0), Bridge3D.from_modal(bridge), contact, rail_irregularities(profiles, -float(approach)),
        np.atleast_1d(np.asarray(points, dtype=float)), float(approach), train.name, names, np.array([at for _, at in train.pivots], dtype=float),
        _sigmas(profiles), curve, track,
    )  # fmt: skip


def with_irregularities(setup: Setup3D, profiles: RailProfiles | None) -> Setup3D:
    """The same setup over another realisation (the contact tables and matrices are reused)."""
    return dataclasses.replace(setup, irregularities=rail_irregularities(profiles, -setup.approach), sigmas=_sigmas(profiles))


def _sigmas(profiles: RailProfiles | None) -> tuple:
    return () if profiles is None else tuple(profiles.sigmas)


def sweep_profiles_3d(bridge: ModalBridge, train: VehicleTrain, irregularity: str, realisations: int, seed: int, approach: float, measured: RailProfiles | None = None):
    """The per-rail realisations of a train's 3D crossings (seeds seed, seed + 1, ... as the vertical
    sweep numbers them), their measured level sigmas in the D1 band and the level target:
    ([None], [], None) for smooth track; for 'file' the `measured` profiles on the crossing's grid
    (zero outside their range), their level sigma as measured over the file and no target."""
    from eurocheck.ttbi.irregularity import PROFILE_CLASSES, level_sigma_target
    from eurocheck.ttbi.rail_irregularity import rail_profile_set

    if irregularity == "none":
        return [None], [], None
    if irregularity == "file":
        if measured is None:
            raise Model3DError("irregularity 'file' needs the measured per-rail profiles (ttbi.profile_file)")
        level = [s.measured for s in measured.sigmas if s.component == "level" and np.isfinite(s.measured)]  # (none: a file under 75 m)
        return [_on_grid(measured, irregularity_grid(bridge, train, approach))], level, None
    if irregularity not in PROFILE_CLASSES:
        raise Model3DError(f"irregularity '{irregularity}' with the 3D model: a generated class, 'file' or 'none'")
    cls = PROFILE_CLASSES[irregularity]
    runs = list(rail_profile_set(cls, irregularity_grid(bridge, train, approach), seed, realisations).realisations)
    sigmas = [next(s.measured for s in r.sigmas if s.component == "level") for r in runs]
    return runs, sigmas, level_sigma_target(cls)


def _on_grid(measured: RailProfiles, x: np.ndarray) -> RailProfiles:
    """The measured rails interpolated onto the crossing's grid x [m], placed by their x (0 at the
    deck's start), zero outside their range and tapered to zero at each end of the file
    (irregularity.placed_measured, as the vertical-plane model places its file), so that the rails
    do not step from zero to the file's first value under the wheels; the sigmas stay those
    measured over the file."""
    rails = [placed_measured(x, measured.x, r) for r in (measured.z_left, measured.z_right, measured.y_left, measured.y_right)]
    return dataclasses.replace(measured, x=x, z_left=rails[0], z_right=rails[1], y_left=rails[2], y_right=rails[3])
