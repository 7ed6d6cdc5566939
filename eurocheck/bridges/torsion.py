"""Torsion and lateral bending of beam bridges on fork supports: closed forms.

A fork support holds the deck's vertical and lateral displacement and its rotation about the
deck axis (phi = 0) and leaves the warping free, so every span twists on its own: the torsion
of a span is statically determinate whatever the continuity in bending. Sign convention as in
`fe_beam`: phi positive turns the +y side down, so a point at lateral position y moves down by
w + y phi.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
# scipy.linalg is imported in the functions that use it: at the top it would cost every command line
# 0.2-0.4 s of start-up (issue 12), and most runs never call them.

#: Track gauge over which deck twist is measured (EN 1990:2002+A1:2005, A2.4.4.2.2(2)) [m].
TWIST_GAUGE = 1.435
#: Height of the rail heads above the deck's shear centre, where the lateral shapes at the rails
#: are taken (v + h_r phi) [m]. [assumed]: not an input; a box or through girder's shear centre
#: lies some 1 to 1.5 m below the deck top and the rail heads 0.2 m (slab) to 0.75 m (ballast)
#: above it.
RAIL_HEIGHT_ABOVE_SHEAR_CENTRE = 1.5


def _compliance(x: np.ndarray, starts: np.ndarray, ends: np.ndarray, GJ: np.ndarray) -> np.ndarray:
    """C(x) = integral from 0 to x of ds / GJ(s) for piecewise-constant GJ [rad/(N m) m]."""
    x = np.asarray(x, dtype=float)
    inside = np.clip(x[..., None], starts, ends) - starts  # (..., n_pieces)
    return np.sum(inside / GJ, axis=-1)


def torsion_influence(x: np.ndarray, a: np.ndarray, supports: np.ndarray, starts: np.ndarray, ends: np.ndarray, GJ: np.ndarray) -> np.ndarray:
    """Rotation phi at x under a unit torque at a, fork supports at `supports`, (n_x, n_a) [rad/(N m)].

    With C the torsional compliance from the span's start, a unit torque at a in span [s0, s1]
    gives phi(x) = C(x) (C(s1) - C(a)) / C(s1) for x <= a and (C(s1) - C(x)) C(a) / C(s1) for
    x >= a; zero in the other spans (uniform GJ: phi(x) = x (L - a) / (GJ L) for x <= a).

    Args:
        x (ndarray): places [m]. a (ndarray): torque positions [m].
        supports (ndarray): support positions, ascending [m].
        starts, ends, GJ (ndarray): pieces of constant torsional stiffness [m, m, N m2].
    """
    x, a = np.atleast_1d(np.asarray(x, dtype=float)), np.atleast_1d(np.asarray(a, dtype=float))
    span_of = lambda s: np.clip(np.searchsorted(supports, s, side="right") - 1, 0, supports.size - 2)  # noqa: E731
    ix, ia = span_of(x), span_of(a)
    C = lambda s: _compliance(s, starts, ends, GJ)  # noqa: E731
    c_x = C(x) - C(supports[ix])
    c_a = C(a) - C(supports[ia])
    c_span = C(supports[ia + 1]) - C(supports[ia])
    left = c_x[:, None] * (c_span - c_a)[None, :] / c_span[None, :]
    right = (c_span[None, :] - c_x[:, None]) * c_a[None, :] / c_span[None, :]
    phi = np.where(x[:, None] <= a[None, :], left, right)
    on = (ix[:, None] == ia[None, :]) & (x[:, None] >= supports[0]) & (x[:, None] <= supports[-1]) & (a[None, :] >= supports[0]) & (a[None, :] <= supports[-1])
    return np.where(on, phi, 0.0)


@dataclass(frozen=True)
class SpanModes3D:
    """Modes of a uniform fork-supported span: every mode j has the shape sin(j pi x / L) in each
    field, with amplitudes (w, v, phi) per unit modal mass [1/sqrt(kg), 1/sqrt(kg), rad/sqrt(kg)]."""

    harmonic: np.ndarray  # j
    frequencies: np.ndarray  # [Hz]
    amplitudes: np.ndarray  # (n_modes, 3)
    dominant: np.ndarray  # "w", "v" or "phi"


def simple_span_modes(L: float, m: float, EI: float, EI_y: float | None, GJ: float | None, I_m: float | None, e_y: float, e_z: float, j_max: int) -> SpanModes3D:
    """Coupled bending-torsion modes of a uniform span on fork supports, harmonics 1 ... j_max.

    Each harmonic reduces to a 3 x 3 (or smaller) eigenproblem: stiffness diag(EI k^4, EI_y k^4,
    GJ k^2), mass m [[1, 0, e_y], [0, 1, e_z], [e_y, e_z, I_m / m]] per length, k = j pi / L
    (Clough & Penzien, Dynamics of Structures, 2nd ed., 18-3, for the uncoupled frequencies).

    Args:
        L (float): span [m]. m (float): mass per length [kg/m]. EI, EI_y (float): vertical and
            lateral bending stiffness [N m2] (EI_y None: no lateral field). GJ (float): torsional
            stiffness [N m2] and I_m (float): polar mass inertia about the shear centre [kg m2/m]
            (None: no torsion). e_y, e_z (float): mass centre from the shear centre [m].
        j_max (int): highest harmonic [-].
    """
    import scipy.linalg
    fields = ["w"] + (["v"] if EI_y is not None else []) + (["phi"] if GJ is not None else [])
    out_j, out_f, out_a, out_d = [], [], [], []
    for j in range(1, j_max + 1):
        k = j * np.pi / L
        stiff = {"w": EI * k**4, "v": (EI_y or 0.0) * k**4, "phi": (GJ or 0.0) * k**2}
        K = np.diag([stiff[f] for f in fields]) * L / 2.0
        full = np.array([[m, 0.0, m * e_y], [0.0, m, m * e_z], [m * e_y, m * e_z, I_m or 0.0]])
        index = [("w", "v", "phi").index(f) for f in fields]
        M = full[np.ix_(index, index)] * L / 2.0  # integral of sin^2 over the span
        values, vectors = scipy.linalg.eigh(K, M)  # M-orthonormal
        for n in range(len(fields)):
            amplitude = np.zeros(3)
            amplitude[index] = vectors[:, n]
            shares = amplitude[index] * (M @ vectors[:, n])
            dominant = fields[int(np.argmax(shares))]
            amplitude *= np.sign(amplitude[("w", "v", "phi").index(dominant)])
            out_j.append(j)
            out_f.append(np.sqrt(max(values[n], 0.0)) / (2 * np.pi))
            out_a.append(amplitude)
            out_d.append(dominant)
    order = np.argsort(out_f, kind="stable")
    return SpanModes3D(np.array(out_j)[order], np.array(out_f)[order], np.array(out_a)[order], np.array(out_d)[order])


@dataclass(frozen=True)
class DeckTorsion:
    """The torsion of a beam bridge for static effects: fork supports, pieces of constant GJ, the
    tracks' lateral positions from the shear centre [m] and the track the moving loads use."""

    supports: np.ndarray
    starts: np.ndarray
    ends: np.ndarray
    GJ: np.ndarray
    tracks: tuple[float, ...]
    loaded_track: float

    def influence(self, x: np.ndarray, a: np.ndarray) -> np.ndarray:
        """Rotation at x under a unit torque at a, (n_x, n_a) [rad/(N m)]."""
        return torsion_influence(x, a, self.supports, self.starts, self.ends, self.GJ)
