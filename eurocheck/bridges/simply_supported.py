"""Simply supported Euler-Bernoulli beam: closed-form modes and static deflections."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np


def natural_frequency(j: int | np.ndarray, L: float, EI: float, m: float) -> np.ndarray:
    """Natural bending frequency n_j of a simply supported uniform beam [Hz].

    Clough & Penzien, Dynamics of Structures, 2nd ed., eq. 18-35 (n_j = j^2 pi / (2 L^2) sqrt(EI/m)).

    Args:
        j (int): mode number [-].
        L (float): span [m].
        EI (float): bending stiffness [N m2].
        m (float): mass per unit length [kg/m].
    """
    j = np.asarray(j, dtype=float)
    return j**2 * np.pi / (2.0 * L**2) * np.sqrt(EI / m)


def bending_stiffness_from_frequency(n0: float, L: float, m: float) -> float:
    """Bending stiffness EI giving the first natural frequency n0 [N m2].

    Inverse of `natural_frequency` for j = 1.

    Args:
        n0 (float): first natural frequency [Hz].
        L (float): span [m].
        m (float): mass per unit length [kg/m].
    """
    return m * (2.0 * L**2 * n0 / np.pi) ** 2


def point_load_deflection(x: np.ndarray, a: np.ndarray, L: float, EI: float) -> np.ndarray:
    """Deflection at x due to a unit downward point load at a, simply supported beam [m/N].

    Roark's Formulas for Stress and Strain, 7th ed., Table 8.1, case 1e.

    Broadcasts over x and a; zero where the load is off the span.

    Args:
        x (ndarray): evaluation points [m].
        a (ndarray): load positions [m].
        L (float): span [m].
        EI (float): bending stiffness [N m2].
    """
    x, a = np.broadcast_arrays(np.asarray(x, dtype=float), np.asarray(a, dtype=float))
    on_span = (a >= 0.0) & (a <= L)
    # Maxwell reciprocity: swap so that the formula for x <= a is used everywhere.
    left = np.minimum(x, a)
    right = np.maximum(x, a)
    b = L - right
    w = b * left * (L**2 - b**2 - left**2) / (6.0 * EI * L)
    return np.where(on_span, w, 0.0)


def dead_load_deflection(L: float, m: float, EI: float, g: float = 9.81) -> float:
    """Midspan deflection of a simply supported span under its own weight m g [m].

    Roark's Formulas for Stress and Strain, 7th ed., Table 8.1, case 2e (5 q L^4 / (384 EI)).

    Args:
        L (float): span [m]. m (float): mass per length [kg/m]. EI (float): bending stiffness [N m2].
        g (float): gravity [m/s2].
    """
    return 5.0 * m * g * L**4 / (384.0 * EI)


@dataclass(frozen=True)
class SimplySupportedBeam:
    """A uniform simply supported beam reduced to its first bending modes.

    Mode j: shape sin(j pi x / L), modal mass m L / 2, frequency `natural_frequency`.
    """

    span: float
    mass_per_length: float
    bending_stiffness: float
    mode_numbers: np.ndarray
    damping_ratios: np.ndarray

    @property
    def frequencies(self) -> np.ndarray:
        """Natural frequencies of the retained modes [Hz]."""
        return natural_frequency(self.mode_numbers, self.span, self.bending_stiffness, self.mass_per_length)

    @property
    def angular_frequencies(self) -> np.ndarray:
        return 2.0 * np.pi * self.frequencies

    @property
    def modal_masses(self) -> np.ndarray:
        return np.full(self.mode_numbers.shape, self.mass_per_length * self.span / 2.0)

    def shapes(self, x: np.ndarray) -> np.ndarray:
        """Mode shapes at positions x, shape (len(x), n_modes) [-]; zero off the span."""
        x = np.atleast_1d(np.asarray(x, dtype=float))
        phi = np.sin(np.pi * np.outer(x, self.mode_numbers) / self.span)
        return np.where(((x >= 0.0) & (x <= self.span))[:, None], phi, 0.0)

    def modal_static_flexibility(self) -> np.ndarray:
        """1 / (M_j omega_j^2) for each retained mode [m/N per unit shape]."""
        return 1.0 / (self.modal_masses * self.angular_frequencies**2)


def modes_up_to(L: float, EI: float, m: float, f_limit: float) -> np.ndarray:
    """Mode numbers j = 1, 2, ... with n_j <= f_limit (at least mode 1)."""
    n1 = float(natural_frequency(1, L, EI, m))
    j_max = max(1, int(np.floor(np.sqrt(f_limit / n1) * (1 + 1e-12))))
    return np.arange(1, j_max + 1)
