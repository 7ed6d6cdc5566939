"""Hertz and Kalker constants along a ContactTable: what the 3D integrator needs per lateral shift.

For the tread contact of one wheel at every tabulated shift: the Hertz constant C_H and the
ellipse (hertz.py) under a reference wheel load, and Kalker's creep coefficients (creep.py).
The ellipse shape does not depend on the load, its size grows as N^(1/3): the integrator scales
a, b by (N/N_ref)^(1/3) and f11, f22 by (N/N_ref)^(2/3), f23 by N, f33 by (N/N_ref)^(4/3).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from eurocheck.wheel_rail.creep import creep_coefficients
from eurocheck.wheel_rail.geometry import ContactTable
from eurocheck.wheel_rail.hertz import POISSON_RATIO, YOUNG_MODULUS, hertz_contact, relative_curvatures


@dataclass(frozen=True)
class ContactConstants:
    """Per tabulated shift y [m]: C_H [N/m^1.5], a, b [m] at N_ref, f11, f22 [N], f23 [N*m], f33 [N*m^2]."""

    y: np.ndarray
    N_ref: float
    C_H: np.ndarray
    a: np.ndarray
    b: np.ndarray
    f11: np.ndarray
    f22: np.ndarray
    f23: np.ndarray
    f33: np.ndarray


def tread_constants(table: ContactTable, side: str, N_ref: float, E: float = YOUNG_MODULUS, nu: float = POISSON_RATIO) -> ContactConstants:
    """Hertz and Kalker constants of the `side` ("L" or "R") tread contact at every shift of `table`.

    N_ref [N] reference normal force; E [Pa], nu [-] of both steels (G = E / (2 (1 + nu))).
    Raises ValueError where the contact is conformal (non-convex relative curvature).
    """
    columns = np.array([tread_constants_at(table, side, k, N_ref, E, nu) for k in range(table.y.size)]).T
    return ContactConstants(table.y.copy(), float(N_ref), *columns)


def tread_constants_at(table: ContactTable, side: str, k: int, N_ref: float, E: float = YOUNG_MODULUS, nu: float = POISSON_RATIO) -> tuple[float, ...]:
    """tread_constants at the table's shift k alone: (C_H, a, b, f11, f22, f23, f33) [SI]."""
    r, gamma = getattr(table, f"r_{side}")[k], getattr(table, f"gamma_{side}")[k]
    A, B = relative_curvatures(r, gamma, getattr(table, f"kappa_wheel_{side}")[k], getattr(table, f"kappa_rail_{side}")[k])
    contact = hertz_contact(A, B, N_ref, E, nu)
    f = creep_coefficients(contact.a, contact.b, nu, E / (2.0 * (1.0 + nu)))
    return (contact.C_H, contact.a, contact.b, f.f11, f.f22, f.f23, f.f33)
