"""Static responses of a simply supported beam: axle trains, modal quasi-static, Load Model 71."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from eurocheck.bridges.simply_supported import SimplySupportedBeam, point_load_deflection
from eurocheck.codes import en1991_2
from eurocheck.trains.axles import AxleTrain

_GAUSS_2 = np.array([-1.0, 1.0]) / np.sqrt(3.0)


def distributed_load_deflection(x: np.ndarray, c: np.ndarray, d: np.ndarray, q: float, L: float, EI: float) -> np.ndarray:
    """Deflection at x due to a uniform load q on [c, d], simply supported beam [m].

    Integral of `point_load_deflection` over the loaded length. The influence function is a
    cubic polynomial on each side of x, so two-point Gauss-Legendre quadrature on each side
    is exact. Broadcasts over x, c and d.

    Args:
        x (ndarray): evaluation points [m].
        c, d (ndarray): start and end of the loaded length [m], clipped to the span.
        q (float): load intensity [N/m].
        L (float): span [m]. EI (float): bending stiffness [N m2].
    """
    x, c, d = np.broadcast_arrays(*(np.asarray(v, dtype=float) for v in (x, c, d)))
    c = np.clip(c, 0.0, L)
    d = np.clip(d, 0.0, L)
    total = np.zeros(x.shape)
    for lo, hi in ((c, np.clip(x, c, d)), (np.clip(x, c, d), d)):
        half = 0.5 * (hi - lo)
        mid = 0.5 * (hi + lo)
        for g in _GAUSS_2:
            total += half * point_load_deflection(x, mid + g * half, L, EI)
    return q * total


@dataclass(frozen=True)
class StaticMaximum:
    """Largest static deflection [m] at `x` [m] with the load's first axle at `position` [m]."""

    value: float
    x: float
    position: float


def lm71_deflection(L: float, EI: float, n_positions: int = 801, n_points: int = 401) -> StaticMaximum:
    """Largest deflection of a simply supported span under Load Model 71 (alpha = Phi = 1) [m].

    EN 1991-2:2003, 6.3.2, Figure 6.1: four 250 kN axles at 1.6 m and 80 kN/m beyond 0.8 m
    of the outer axles. Every influence ordinate of a simply supported span is positive, so
    the distributed load covers the whole span outside the axle zone; the axle group is moved
    across the span and the deflection read at every point.

    Args:
        L (float): span [m]. EI (float): bending stiffness [N m2].
    """
    zone = (en1991_2.LM71_AXLE_COUNT - 1) * en1991_2.LM71_AXLE_SPACING + 2 * en1991_2.LM71_CLEAR_DISTANCE
    first = np.linspace(-zone, L, n_positions)  # first axle position
    x = np.linspace(0.0, L, n_points)
    axles = first[:, None] + en1991_2.LM71_CLEAR_DISTANCE + en1991_2.LM71_AXLE_SPACING * np.arange(en1991_2.LM71_AXLE_COUNT)
    X = x[None, :, None]
    w = en1991_2.LM71_AXLE_LOAD * point_load_deflection(X, axles[:, None, :], L, EI).sum(axis=2)
    zone_start = first[:, None]
    zone_end = zone_start + zone
    q = en1991_2.LM71_DISTRIBUTED_LOAD
    w += distributed_load_deflection(x[None, :], 0.0, zone_start, q, L, EI)
    w += distributed_load_deflection(x[None, :], zone_end, L, q, L, EI)
    i, k = np.unravel_index(np.argmax(w), w.shape)
    return StaticMaximum(value=float(w[i, k]), x=float(x[k]), position=float(first[i] + en1991_2.LM71_CLEAR_DISTANCE))


def train_static_maxima(beam: SimplySupportedBeam, train: AxleTrain, points: np.ndarray, step: float | None = None, exact: bool = False) -> np.ndarray:
    """Largest static displacement under `train` at each point, over all train positions [m].

    With `exact=False` the retained modes of the dynamic analysis are used (q_j = F_j / (M_j
    omega_j^2)), so that phi'_dyn = max|y_dyn| / max y_stat - 1 measures dynamics alone; with
    `exact=True` the beam formula (`point_load_deflection`), for design effects.

    Args:
        beam: modal model. train: axle offsets [m] and loads [N].
        points (ndarray): output positions [m].
        step (float): spacing of the first-axle positions [m] (default L / 2000).
    """
    points = np.atleast_1d(np.asarray(points, dtype=float))
    L = beam.span
    h = step if step is not None else L / 2000.0
    head = np.arange(0.0, train.length + L + h, h)
    if exact:
        influence = lambda a: point_load_deflection(points[:, None], a[None, :], L, beam.bending_stiffness)  # noqa: E731
    else:
        flexibility = beam.modal_static_flexibility() * beam.shapes(points)  # (n_points, n_modes)
        influence = lambda a: flexibility @ beam.shapes(a).T  # noqa: E731
    y = np.zeros((points.size, head.size))
    for offset, load in zip(train.offsets, train.loads):
        i0 = int(np.searchsorted(head, offset))
        i1 = int(np.searchsorted(head, offset + L, side="right"))
        y[:, i0:i1] += load * influence(head[i0:i1] - offset)
    return np.abs(y).max(axis=1)
