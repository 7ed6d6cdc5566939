"""Irregularities per rail: level, alignment, cross-level and gauge, generated to target sigmas
in an EN 13848 band, or read from a measured CSV, with the sigma of every component.

Axes and signs (right-handed, as the vehicle models): x along the track in the running direction,
y lateral, positive to the right, z vertical, positive downwards (a dip is positive, as the
vertical-plane TTBI's profile). Per rail, z_L, z_R [m] and y_L, y_R [m]; the components:

    level       w = (z_L + z_R) / 2         (what the vertical-plane TTBI runs on)
    cross-level c = z_R - z_L               (positive: the left rail higher)
    alignment   a = (y_L + y_R) / 2         (positive: both rails to the right)
    gauge       g = y_R - y_L               (positive: the gauge wider than nominal)

so z_L = w - c/2, z_R = w + c/2, y_L = a - g/2, y_R = a + g/2. The German spectra give the
cross-level as an angle; its height difference is c = 2 b theta (b: half the contact distance).

Random phases come from one generator per seed in the order level, alignment, cross-level,
gauge: the level of a set is exactly `irregularity.level_profile` for the same class and seed.
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from eurocheck.errors import InputError, Problem
from eurocheck.io.csv_table import Column, positions_problem, read_table
from eurocheck.ttbi.irregularity import (
    CONTACT_HALF_DISTANCE,
    D1_BAND,
    S_german,
    S_german_alignment,
    S_german_cross_level,
    S_german_gauge,
    ProfileClass,
    band_sigma,
    cosine_sum,
    random_phases,
    record_sigma,
    scaled_to_sigma,
    uniform_grid,
    wave_grid,
)
from eurocheck.units import LENGTH

COMPONENTS = ("level", "alignment", "cross_level", "gauge")


@dataclass(frozen=True)
class ComponentSigma:
    """The measured sigma of one component in a band next to its target [m]."""

    component: str
    band: tuple[float, float]  # wavelengths [m]
    measured: float  # [m]
    target: float | None  # [m]; None for a measured profile
    target_source: str  # "EN 13848 / D5.1 target x scale", "PSD integral x scale" or "measured"


@dataclass(frozen=True)
class RailProfiles:
    """One realisation (or a measured set) of the four rail profiles on a uniform grid x [m]."""

    x: np.ndarray
    z_left: np.ndarray  # [m], positive down
    z_right: np.ndarray
    y_left: np.ndarray  # [m], positive to the right
    y_right: np.ndarray
    seed: int | None  # None for a measured profile
    sigmas: tuple[ComponentSigma, ...]

    @property
    def level(self) -> np.ndarray:
        return 0.5 * (self.z_left + self.z_right)

    @property
    def cross_level(self) -> np.ndarray:
        return self.z_right - self.z_left

    @property
    def alignment(self) -> np.ndarray:
        return 0.5 * (self.y_left + self.y_right)

    @property
    def gauge(self) -> np.ndarray:
        return self.y_right - self.y_left

    def component(self, name: str) -> np.ndarray:
        return getattr(self, name)


@dataclass(frozen=True)
class RailProfileSet:
    """The realisations of one class (or one measured set) and their sigmas."""

    profile_class: str
    realisations: tuple[RailProfiles, ...]

    def sigma_rows(self) -> list[tuple[int | None, str, float, float | None]]:
        """(seed, component, measured [m], target [m]) for every component of every realisation."""
        return [(r.seed, s.component, s.measured, s.target) for r in self.realisations for s in r.sigmas]


def rails_from_components(w: np.ndarray, a: np.ndarray, c: np.ndarray, g: np.ndarray) -> tuple[np.ndarray, ...]:
    """(z_L, z_R, y_L, y_R) [m] from level w, alignment a, cross-level c and gauge g [m] (signs above)."""
    return w - 0.5 * c, w + 0.5 * c, a - 0.5 * g, a + 0.5 * g


def component_spectra(profile: ProfileClass, Omega: np.ndarray, b: float = CONTACT_HALF_DISTANCE) -> dict[str, np.ndarray]:
    """The one-sided PSD of each component of a German-PSD class [m2 / (rad/m)]; the cross-level
    as the height difference of the rails, (2 b)^2 times the angle's spectrum."""
    if profile.psd != "german" or profile.A_a is None or profile.A_g is None:
        raise ValueError(f"irregularity class {profile.name!r} has no alignment or gauge spectrum: per-rail profiles need a German-PSD class with A_a and A_g")
    return {
        "level": S_german(Omega, profile.A_v),
        "alignment": S_german_alignment(Omega, profile.A_a),
        "cross_level": (2 * b) ** 2 * S_german_cross_level(Omega, profile.A_v, b),
        "gauge": S_german_gauge(Omega, profile.A_g),
    }


def component_sigma_expected(profile: ProfileClass, component: str, band: tuple[float, float] = D1_BAND) -> float:
    """sqrt of the component's PSD integrated over the band [m] (no scale factor)."""
    Omega = np.geomspace(2 * np.pi / band[1], 2 * np.pi / band[0], 4001)
    return float(np.sqrt(np.trapezoid(component_spectra(profile, Omega)[component], Omega)))


def _target(profile: ProfileClass, component: str) -> tuple[float | None, str]:
    """The D1 target of a component (a class's EN 13848 value times its scale), None where it has none."""
    given = {"level": profile.sigma_level, "alignment": profile.sigma_alignment}.get(component)
    return (profile.scale * given, "EN 13848 / D5.1 target x scale") if given is not None else (None, "PSD integral x scale")


def rail_profiles(profile: ProfileClass, x: np.ndarray, seed: int, n_waves: int = 2000) -> RailProfiles:
    """One seeded realisation of the four components of a German-PSD class on the grid x [m]:
    level and alignment scaled to the class's D1 targets times its scale where it has them
    (their measured sigma then equals the target), cross-level and gauge at the PSD's amplitudes
    times the scale (their target is then the PSD's band sigma times the scale)."""
    Omega, dOmega = wave_grid(profile.band, n_waves)
    spectra = component_spectra(profile, Omega)
    rng = np.random.default_rng(seed)
    values, sigmas = {}, []
    for name in COMPONENTS:  # the draw order fixes every component's phases by the seed
        r = cosine_sum(x, Omega, spectra[name], dOmega, random_phases(rng, n_waves))
        target, source = _target(profile, name)
        if target is None:
            r, target = profile.scale * r, profile.scale * component_sigma_expected(profile, name)
        else:
            r = scaled_to_sigma(x, r, target)
        values[name] = r
        sigmas.append(ComponentSigma(name, D1_BAND, band_sigma(x, r), target, source))
    rails = rails_from_components(values["level"], values["alignment"], values["cross_level"], values["gauge"])
    return RailProfiles(x, *rails, seed, tuple(sigmas))


def rail_profile_set(profile: ProfileClass, x: np.ndarray, seed: int, realisations: int) -> RailProfileSet:
    """`realisations` sets with seeds seed, seed + 1, ... (as the TTBI sweep numbers them)."""
    return RailProfileSet(profile.name, tuple(rail_profiles(profile, x, seed + k) for k in range(realisations)))


RAIL_COLUMNS = [Column("x", LENGTH), Column("z_left", LENGTH), Column("z_right", LENGTH), Column("y_left", LENGTH, required=False), Column("y_right", LENGTH, required=False)]


def read_rail_profiles(path: Path, key: str = "ttbi.profile_file", step: float = 0.05) -> RailProfileSet:
    """Measured per-rail profiles from a CSV with units in the header: x, z_left, z_right and
    optionally y_left, y_right (lengths, e.g. `z_left [mm]`; signs as above), resampled by linear
    interpolation on a uniform grid of `step` [m] over the measured length; the sigma in D1 of
    each component present (lateral ones zero where the file has none)."""
    table = read_table(path, RAIL_COLUMNS, key)
    x_measured = table.columns["x"]
    problem = positions_problem(x_measured, path, key)
    if problem is not None:
        raise InputError([problem])
    x = uniform_grid(x_measured, step)
    on_grid = {name: np.interp(x, x_measured, table.columns[name]) if name in table.columns else np.zeros_like(x) for name in ("z_left", "z_right", "y_left", "y_right")}
    lateral = "y_left" in table.columns
    if lateral != ("y_right" in table.columns):  # one rail alone gives neither alignment nor gauge
        raise InputError([Problem(str(path), key, "columns y_left and y_right together, or neither", "only one of them")])
    measured = RailProfiles(x, on_grid["z_left"], on_grid["z_right"], on_grid["y_left"], on_grid["y_right"], None, ())
    names = COMPONENTS if lateral else ("level", "cross_level")
    sigmas = tuple(ComponentSigma(n, D1_BAND, record_sigma(x, measured.component(n)), None, "measured") for n in names)
    return RailProfileSet(str(path), (dataclasses.replace(measured, sigmas=sigmas),))
