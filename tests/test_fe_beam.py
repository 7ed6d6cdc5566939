"""Finite-element beam (groundwork for continuous bridges) against closed forms."""

import numpy as np
import pytest

from eurocheck.bridges.fe_beam import deflection_influence, mesh_spans, modes
from eurocheck.bridges.simply_supported import natural_frequency, point_load_deflection

EI, m, L = 65e9, 15e3, 20.0


def _lambda(f):
    """Frequency parameter lambda = beta L, with beta^4 = omega^2 m / EI."""
    return np.sqrt(2 * np.pi * f * np.sqrt(m / EI)) * L


def test_single_span_matches_the_simply_supported_formula():
    """Clough & Penzien eq. 18-35: n_j = j^2 pi/(2 L^2) sqrt(EI/m); 24 elements: within 2e-5 up to mode 3."""
    fe = modes(mesh_spans([L], [EI], [m]), 3)
    np.testing.assert_allclose(fe.frequencies, natural_frequency(np.arange(1, 4), L, EI, m), rtol=2e-5)
    # mass-normalised: integral of m phi^2 = 1
    x = np.linspace(0, L, 4001)
    phi = fe.shapes(x)
    np.testing.assert_allclose(np.trapezoid(m * phi**2, x, axis=0), 1.0, rtol=1e-5)


def test_two_equal_spans():
    """Two equal continuous spans (Blevins, Formulas for Natural Frequency and Mode Shape, Table 8-1):
    lambda_1 = pi (each span simply supported), lambda_2 = 3.9266 (root of tan x = tanh x)."""
    fe = modes(mesh_spans([L, L], [EI] * 2, [m] * 2), 2)
    from scipy.optimize import brentq

    root = brentq(lambda x: np.tan(x) - np.tanh(x), 3.5, 4.5)
    np.testing.assert_allclose(_lambda(fe.frequencies), [np.pi, root], rtol=1e-5)


def test_three_equal_spans():
    """Three equal continuous spans (Blevins, Table 8-1): lambda = 3.1416, 3.5564, 4.2975."""
    fe = modes(mesh_spans([L, L, L], [EI] * 3, [m] * 3), 3)
    np.testing.assert_allclose(_lambda(fe.frequencies), [np.pi, 3.5564, 4.2975], rtol=2e-4)


def test_influence_lines():
    """Single span: the beam formula (Roark Table 8.1 case 1e). Two equal spans, unit load at midspan
    of span 1: midspan deflection 23 P L^3 / (1536 EI) (Roark, Table 8.2 continuous beam)."""
    single = mesh_spans([L], [EI], [m])
    a = np.linspace(0, L, 9)
    np.testing.assert_allclose(deflection_influence(single, [7.0], a)[0], point_load_deflection(7.0, a, L, EI), rtol=1e-9, atol=1e-20)
    double = mesh_spans([L, L], [EI] * 2, [m] * 2)
    assert deflection_influence(double, [L / 2], [L / 2])[0, 0] == pytest.approx(23 * L**3 / (1536 * EI), rel=1e-9)
