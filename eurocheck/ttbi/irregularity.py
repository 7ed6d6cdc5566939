"""Track irregularity spectra and profiles: one-sided PSDs, random realisations, band sigma.

r(x) = sqrt(2) sum_n A_n cos(Omega_n x + phi_n), A_n = sqrt(S(Omega_n) dOmega), phases uniform
on [0, 2 pi) from a seeded generator (InBridge4EU D5.1, seed 002, section 3). Positive r is a dip
of the rail (downwards, as every vertical displacement here).

The D5.1 classes carry their EN 13848 targets: `level_profile` scales each realisation so that
its sigma in the D1 band (3-25 m, measured by `band_sigma`) is the target times the class's scale
factor (D5.1 section 3.3; section 5.2.1 runs the alert limit x 1.5 and x 2). The per-rail set
(level, alignment, cross-level, gauge) is in `eurocheck.ttbi.rail_irregularity`.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

#: EN 13848 wavelength bands D1 and D2 [m] (shared/domain/standards.md [public]).
D1_BAND = (3.0, 25.0)
D2_BAND = (25.0, 70.0)
_GERMAN_OMEGA_C, _GERMAN_OMEGA_R, _GERMAN_OMEGA_S = 0.8246, 0.0206, 0.4380  # [rad/m]
_FRA_OMEGA_C = 0.8245  # [rad/m]
#: b: half the distance between the contact points of a wheelset on standard-gauge track [m]
#: (1.500 m between the running circles [assumed: nominal for 1435 mm gauge]).
CONTACT_HALF_DISTANCE = 0.75
#: fewest multiples of the band's longest wavelength a record needs before its sigma is measured
_MIN_RECORD_WAVELENGTHS = 3.0
#: A profile fades in over this length from where the first wheel stands at rest, and each end of a
#: measured file is tapered to zero over it (a quarter of a shorter file), so that no rail steps
#: from zero under a wheel [m]
FADE_IN = 20.0


def S_german(Omega: np.ndarray, A_v: float) -> np.ndarray:
    """German vertical-profile (level) PSD [m2 / (rad/m)].

    S_v = A_v Omega_c^2 / ((Omega^2 + Omega_r^2)(Omega^2 + Omega_c^2)), Omega_c = 0.8246,
    Omega_r = 0.0206 rad/m (shared/domain/standards.md [public]).

    Args:
        Omega (ndarray): spatial angular frequency [rad/m]. A_v (float): roughness constant [m rad].
    """
    return A_v * _GERMAN_OMEGA_C**2 / ((Omega**2 + _GERMAN_OMEGA_R**2) * (Omega**2 + _GERMAN_OMEGA_C**2))


def S_german_alignment(Omega: np.ndarray, A_a: float) -> np.ndarray:
    """German alignment (lateral) PSD [m2 / (rad/m)].

    shared/domain/standards.md [public]: S_a = A_a Omega_c^2 / ((Omega^2 + Omega_r^2)(Omega^2 + Omega_c^2)).

    Args:
        Omega (ndarray): spatial angular frequency [rad/m]. A_a (float): roughness constant [m rad].
    """
    return S_german(Omega, A_a)


def S_german_cross_level(Omega: np.ndarray, A_v: float, b: float = CONTACT_HALF_DISTANCE) -> np.ndarray:
    """German cross-level PSD of the cross-level angle [rad2 / (rad/m)].

    Secondary sources only [verify]: S_c = (A_v / b^2) Omega_c^2 Omega^2 / ((Omega^2 + Omega_r^2)
    (Omega^2 + Omega_c^2)(Omega^2 + Omega_s^2)), Omega_s = 0.4380 rad/m (standards.md), b half the
    contact distance; the form as in public vehicle-dynamics codes (e.g. a MATLAB 'German track
    spectrum' PSD function found by the library search) and the review excerpt at scite.ai
    (report 'experimental-and-numerical-study-on-lQNVGdL'); the original (Claus & Schiehlen 1998 /
    ORE B176) was not read. The height difference of the rails is 2 b times the angle.

    Args:
        Omega (ndarray): spatial angular frequency [rad/m]. A_v (float): roughness constant [m rad].
        b (float): half the distance between the two contact points [m].
    """
    Om2 = Omega**2
    return (A_v / b**2) * _GERMAN_OMEGA_C**2 * Om2 / ((Om2 + _GERMAN_OMEGA_R**2) * (Om2 + _GERMAN_OMEGA_C**2) * (Om2 + _GERMAN_OMEGA_S**2))


def S_german_gauge(Omega: np.ndarray, A_g: float) -> np.ndarray:
    """German gauge PSD [m2 / (rad/m)].

    Secondary sources only [verify]: S_g = A_g Omega_c^2 Omega^2 / ((Omega^2 + Omega_r^2)
    (Omega^2 + Omega_c^2)(Omega^2 + Omega_s^2)), the form the review excerpt at scite.ai names
    (roughness coefficient A_g with Omega_c, Omega_r, Omega_s); the A_g values below are from
    secondary literature, not found in a stored source.

    Args:
        Omega (ndarray): spatial angular frequency [rad/m]. A_g (float): roughness constant [m rad].
    """
    Om2 = Omega**2
    return A_g * _GERMAN_OMEGA_C**2 * Om2 / ((Om2 + _GERMAN_OMEGA_R**2) * (Om2 + _GERMAN_OMEGA_C**2) * (Om2 + _GERMAN_OMEGA_S**2))


def S_fra(Omega: np.ndarray, A_v: float) -> np.ndarray:
    """FRA vertical-profile PSD [m2 / (rad/m)].

    S_v = 0.25 A_v Omega_c^2 / (Omega^2 (Omega^2 + Omega_c^2)), Omega_c = 0.8245 rad/m
    (shared/domain/standards.md [public]).

    Args:
        Omega (ndarray): spatial angular frequency [rad/m]. A_v (float): roughness constant [m2 rad/m].
    """
    return 0.25 * A_v * _FRA_OMEGA_C**2 / (Omega**2 * (Omega**2 + _FRA_OMEGA_C**2))


@dataclass(frozen=True)
class ProfileClass:
    name: str
    psd: str  # "german" or "fra"
    A_v: float  # level [m rad] (FRA: [m2 rad/m])
    band: tuple[float, float]  # wavelengths generated [m]
    source: str
    A_a: float | None = None  # alignment [m rad]; None: no lateral spectrum
    A_g: float | None = None  # gauge [m rad]
    sigma_level: float | None = None  # target sigma of the level in D1 [m]; None: the PSD's amplitudes
    sigma_alignment: float | None = None  # ... of the alignment [m]
    scale: float = 1.0  # multiplies the targets (or the PSD amplitudes where there is none) [-]


_A_G_LOW, _A_G_HIGH = 0.532e-7, 1.032e-7  # German gauge, low / high interference [m rad] [verify]
_A_A_LOW = 2.119e-7
_D51 = "InBridge4EU D5.1 (seed 002, section 3.3), German PSD, 3-150 m"
# D5.1 gives no gauge spectrum: its classes take the low-interference A_g in the ratio of their
# A_a to the low-interference A_a [assumed]; their cross-level follows their own A_v.
_D51_CLASSES = (
    ProfileClass("d51-alert-limit", "german", 6.00e-7, (3.0, 150.0), f"{_D51}, alert limit sigma_D1 1.25 / 0.85 mm", 2.70e-7, _A_G_LOW * 2.70e-7 / _A_A_LOW, 1.25e-3, 0.85e-3),
    ProfileClass("d51-high-quality", "german", 0.60e-7, (3.0, 150.0), f"{_D51}, high quality sigma_D1 0.40 / 0.30 mm", 0.35e-7, _A_G_LOW * 0.35e-7 / _A_A_LOW, 0.40e-3, 0.30e-3),
    ProfileClass("d51-alert-x1.5", "german", 6.00e-7, (3.0, 150.0), f"{_D51}, alert limit sigma_D1 x 1.5 (section 5.2.1)", 2.70e-7, _A_G_LOW * 2.70e-7 / _A_A_LOW, 1.25e-3, 0.85e-3, 1.5),
    ProfileClass("d51-alert-x2", "german", 6.00e-7, (3.0, 150.0), f"{_D51}, alert limit sigma_D1 x 2 (section 5.2.1)", 2.70e-7, _A_G_LOW * 2.70e-7 / _A_A_LOW, 1.25e-3, 0.85e-3, 2.0),
)

PROFILE_CLASSES = {
    p.name: p
    for p in (
        ProfileClass("german-low", "german", 4.032e-7, (3.0, 150.0), "German PSD, low interference [public]", 2.119e-7, _A_G_LOW),
        ProfileClass("german-high", "german", 1.080e-6, (3.0, 150.0), "German PSD, high interference [public]", 6.125e-7, _A_G_HIGH),
        *_D51_CLASSES,
        *(
            ProfileClass(f"fra-{k}", "fra", A * 1e-4, (1.524, 304.8), f"FRA class {k} [public]")
            for k, A in zip(range(1, 7), (1.2107, 1.0181, 0.6816, 0.5376, 0.2095, 0.0339))
        ),
    )
}


def psd(profile: ProfileClass, Omega: np.ndarray) -> np.ndarray:
    """The level PSD of the class [m2 / (rad/m)]."""
    return S_german(Omega, profile.A_v) if profile.psd == "german" else S_fra(Omega, profile.A_v)


def wave_grid(band: tuple[float, float], n_waves: int) -> tuple[np.ndarray, np.ndarray]:
    """Omega_n at the log-centres of n_waves log-spaced bins over the band [rad/m] and the bins' widths."""
    edges = np.geomspace(2 * np.pi / band[1], 2 * np.pi / band[0], n_waves + 1)  # every decade resolved
    return np.sqrt(edges[1:] * edges[:-1]), np.diff(edges)


#: Points per block of cosine_sum: fixed, so that a grid's values do not depend on its length; and
#: blocks evaluated together.
_BLOCK = 256
_GROUP = 64


def cosine_sum(x: np.ndarray, Omega: np.ndarray, S: np.ndarray, dOmega: np.ndarray, phase: np.ndarray) -> np.ndarray:
    """sqrt(2) sum_n sqrt(S_n dOmega_n) cos(Omega_n x + phi_n) (D5.1, seed 002, eq. 3) [unit of
    sqrt(S dOmega)] on a uniform grid x [m].

    In blocks of _BLOCK points: with x = x_b + j dx in the block starting at x_b and
    theta_b = Omega x_b + phi, cos(Omega x + phi) = cos(Omega j dx) cos(theta_b) - sin(Omega j dx)
    sin(theta_b), so the sum over the waves is two matrix products of the block's cos and sin of
    Omega j dx, the same in every block, with every block's start values times the amplitudes:
    N M multiply-adds instead of N M cosines (a 15 000-point grid of 2000 waves: 1.9 s before,
    0.15 s). Each block starts from its own x_b, so rounding does not accumulate along x. The
    products are numpy's einsum loops, not BLAS, whose sums change in the last bits with its thread
    count: the profile is the same bits in every process; _GROUP blocks at a time, which changes
    no bit (each block's sums are its own) and holds the working memory besides the result to
    about 8 M (3 _BLOCK + 3 _GROUP) bytes (15 MB for 2000 waves) whatever the grid's length."""
    x = np.asarray(x, dtype=float)
    amplitude = np.sqrt(2.0 * S * dOmega)
    if x.size < 2:
        return np.cos(np.outer(x, Omega) + phase) @ amplitude
    dx = float(x[1] - x[0])
    tolerance = 1e-9 * dx + 4.0 * np.spacing(np.abs(x).max())  # the floats' own spacing far from 0
    if not (dx > 0.0 and np.abs(np.diff(x) - dx).max() <= tolerance):  # (written so that a NaN fails it)
        raise ValueError("cosine_sum needs a uniform, increasing grid x of finite values")
    along = np.outer(dx * np.arange(_BLOCK), Omega)  # (block, waves)
    cos_along, sin_along = np.cos(along), np.sin(along)
    starts = x[::_BLOCK]
    out = np.empty(starts.size * _BLOCK)
    for first in range(0, starts.size, _GROUP):
        theta = np.outer(starts[first : first + _GROUP], Omega) + phase  # (blocks, waves)
        values = np.einsum("jm,bm->bj", cos_along, amplitude * np.cos(theta)) - np.einsum("jm,bm->bj", sin_along, amplitude * np.sin(theta))
        out[first * _BLOCK : (first + theta.shape[0]) * _BLOCK] = values.ravel()
    return out[: x.size]


def random_phases(rng: np.random.Generator, n_waves: int) -> np.ndarray:
    return rng.uniform(0.0, 2 * np.pi, n_waves)


def realisation(profile: ProfileClass, x: np.ndarray, seed: int, n_waves: int = 2000) -> np.ndarray:
    """One random level r(x) [m] of the class's PSD over its wavelength band, reproducible by
    `seed`; not scaled to a target (see `level_profile`)."""
    Omega, dOmega = wave_grid(profile.band, n_waves)
    return cosine_sum(x, Omega, psd(profile, Omega), dOmega, random_phases(np.random.default_rng(seed), n_waves))


def band_sigma(x: np.ndarray, r: np.ndarray, band: tuple[float, float] = D1_BAND) -> float:
    """Standard deviation of r in a wavelength band [m], by a zero-phase 4th-order Butterworth
    band-pass in space (EN 13848 measures sigma in the D1 band, 3-25 m) [m]."""
    import scipy.signal  # here, not at the top: the loader imports this module, scipy.signal takes ~1 s

    dx = float(x[1] - x[0])
    nyquist = 0.5 / dx  # [1/m]
    sos = scipy.signal.butter(4, [1.0 / band[1] / nyquist, 1.0 / band[0] / nyquist], btype="bandpass", output="sos")
    filtered = scipy.signal.sosfiltfilt(sos, r)
    # ignore the filter's start-up over one longest wavelength at each end
    keep = slice(int(band[1] / dx), r.size - int(band[1] / dx))
    return float(np.std(filtered[keep]))


def scaled_to_sigma(x: np.ndarray, r: np.ndarray, target: float, band: tuple[float, float] = D1_BAND) -> np.ndarray:
    """r times the factor that makes its `band_sigma` in `band` equal `target` [m].

    Raises ValueError for a record shorter than three of the band's longest wavelengths (its
    sigma is not measurable) or a profile with no content in the band."""
    if x[-1] - x[0] < _MIN_RECORD_WAVELENGTHS * band[1]:
        raise ValueError(f"a profile of {x[-1] - x[0]:.1f} m is too short to measure its sigma in the {band[0]:g}-{band[1]:g} m band (at least {_MIN_RECORD_WAVELENGTHS * band[1]:g} m)")
    measured = band_sigma(x, r, band)
    if not measured > 0.0:
        raise ValueError(f"the profile has no content in the {band[0]:g}-{band[1]:g} m band to scale to sigma {target:g} m")
    return r * (target / measured)


def level_sigma_target(profile: ProfileClass, band: tuple[float, float] = D1_BAND) -> float:
    """The class's level sigma in the D1 band [m]: its target times its scale, or, for a class with
    no target, the PSD's (`band_sigma_expected`) times its scale."""
    if profile.sigma_level is not None and band == D1_BAND:
        return profile.scale * profile.sigma_level
    return profile.scale * band_sigma_expected(profile, band)


def level_profile(profile: ProfileClass, x: np.ndarray, seed: int, n_waves: int = 2000) -> np.ndarray:
    """The level r(x) [m] a crossing runs on: `realisation`, scaled so that its D1 sigma is the
    class's target times its scale (D5.1 classes), or times the scale alone (the PSD's amplitudes)."""
    r = realisation(profile, x, seed, n_waves)
    if profile.sigma_level is None:
        return profile.scale * r
    return scaled_to_sigma(x, r, level_sigma_target(profile))


def band_sigma_expected(profile: ProfileClass, band: tuple[float, float] = D1_BAND) -> float:
    """sqrt of the level PSD integrated over the band: the sigma a long realisation should show [m]."""
    Omega = np.geomspace(2 * np.pi / band[1], 2 * np.pi / band[0], 4001)
    return float(np.sqrt(np.trapezoid(psd(profile, Omega), Omega)))


def smoothstep(ramp: np.ndarray) -> np.ndarray:
    """3 t^2 - 2 t^3 of t clipped to [0, 1]: 0 to 1 with zero slope at both ends [-]."""
    t = np.clip(ramp, 0.0, 1.0)
    return 3 * t**2 - 2 * t**3


def measured_taper(x_first: float, x_last: float) -> float:
    """Length [m] over which each end of a measured file from x_first to x_last [m] is tapered to
    zero: FADE_IN, or a quarter of a shorter file."""
    return min(FADE_IN, 0.25 * float(x_last - x_first))


def placed_measured(x: np.ndarray, x_file: np.ndarray, r_file: np.ndarray) -> np.ndarray:
    """A measured profile r_file at x_file [m] (strictly ascending, at least two points: the
    readers refuse other files) interpolated onto the grid x [m], zero outside the file's range
    and tapered to zero over `measured_taper` at each end of the file [m]."""
    if x_file.size < 2 or np.any(np.diff(x_file) <= 0.0):
        raise ValueError("a measured profile needs strictly ascending positions, at least two")
    taper = measured_taper(x_file[0], x_file[-1])
    fade = smoothstep(np.minimum(x - x_file[0], x_file[-1] - x) / taper)
    return fade * np.interp(x, x_file, r_file, left=0.0, right=0.0)


def record_sigma(x: np.ndarray, r: np.ndarray, band: tuple[float, float] = D1_BAND) -> float:
    """`band_sigma` of a record on the uniform grid x [m], NaN for one shorter than
    _MIN_RECORD_WAVELENGTHS of the band's longest wavelength (its sigma is not measurable) [m]."""
    if x[-1] - x[0] < _MIN_RECORD_WAVELENGTHS * band[1]:
        return float("nan")
    return band_sigma(x, r, band)


def uniform_grid(x_file: np.ndarray, step: float = 0.05) -> np.ndarray:
    """The uniform grid of `step` [m] over a measured file's range x_file [m], on which its
    profiles are resampled (linearly) before their sigma is measured."""
    return np.arange(x_file[0], x_file[-1] + 0.5 * step, step)


def file_sigma(x_file: np.ndarray, r_file: np.ndarray, step: float = 0.05) -> float:
    """`record_sigma` of a measured profile (x_file ascending, not necessarily uniform [m])
    resampled linearly on `uniform_grid` [m]."""
    x = uniform_grid(x_file, step)
    return record_sigma(x, np.interp(x, x_file, r_file))
