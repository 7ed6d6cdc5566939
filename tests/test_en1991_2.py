"""EN 1991-2 clause functions against hand calculations of the published formulas (standards.md)."""

import numpy as np
import pytest

from eurocheck.codes import en1991_2 as en


@pytest.mark.parametrize(
    "material, L, expected",
    [
        ("steel", 10.0, 1.75),  # 0.5 + 0.125 (20 - 10)
        ("composite", 25.0, 0.5),
        ("prestressed_concrete", 15.0, 1.35),  # 1.0 + 0.07 (20 - 15)
        ("prestressed_concrete", 20.0, 1.0),
        ("reinforced_concrete", 5.0, 2.55),  # 1.5 + 0.07 (20 - 5)
        ("reinforced_concrete", 40.0, 1.5),
    ],
)
def test_table_6_6(material, L, expected):
    """EN 1991-2:2003, 6.4.6.3.1, Table 6.6, lower-bound damping [%]."""
    assert en.zeta_lower_bound(material, L) == pytest.approx(expected)


def test_table_6_6_unknown_material():
    with pytest.raises(ValueError, match="unknown material"):
        en.zeta_lower_bound("timber", 10.0)


@pytest.mark.parametrize("L, expected", [(10.0, 0.123 / 0.374), (20.0, (0.374 - 0.256) / (1 - 0.882 - 1.76 + 2.04)), (30.0, 0.0), (45.0, 0.0)])
def test_additional_damping(L, expected):
    """EN 1991-2:2003, 6.4.6.3.1(4), eq. (6.13), evaluated by hand at L = 10 and 20 m; zero from 30 m."""
    assert en.delta_zeta(L) == pytest.approx(expected, rel=1e-9)


def test_dynamic_factors():
    """EN 1991-2:2003, 6.4.5.2, eqs. (6.4) and (6.5) with their bounds, by hand at L_Phi = 4, 16, 100 m."""
    assert en.Phi_2(4.0) == pytest.approx(1.44 / 1.8 + 0.82)
    assert en.Phi_3(16.0) == pytest.approx(2.16 / 3.8 + 0.73)
    assert en.Phi_2(1.0) == 1.67 and en.Phi_3(1.0) == 2.0  # upper bounds
    assert en.Phi_2(100.0) == 1.0 and en.Phi_3(400.0) == 1.0  # lower bounds


def test_frequency_limits():
    """EN 1991-2:2003, 6.4.4, Figure 6.10: 80/L up to 20 m, 23.58 L^-0.592 beyond, 94.76 L^-0.748 upper."""
    assert en.n0_lower_limit(20.0) == pytest.approx(4.0)
    assert en.n0_lower_limit(40.0) == pytest.approx(23.58 * 40**-0.592)
    assert en.n0_upper_limit(20.0) == pytest.approx(94.76 * 20**-0.748)
    # the two branches of the lower limit nearly meet at 20 m (80/20 = 4.0 against 23.58 x 20^-0.592 = 4.03)
    assert en.n0_lower_limit(20.0 + 1e-9) == pytest.approx(4.0, rel=0.01)


def test_acceleration_frequency_limit():
    """EN 1990 A2.4.4.2.1(4)P: frequencies up to the greater of 30 Hz, 1.5 n0 and n3."""
    assert en.acceleration_frequency_limit(5.0, 45.0) == 45.0
    assert en.acceleration_frequency_limit(2.0, 18.0) == 30.0


def test_annex_c_dynamic_increments():
    """EN 1991-2 Annex C (standards.md): phi' = K/(1 - K + K^4) below K = 0.76, else 1.325; phi'' by hand
    for L = 20 m, n0 = 5 Hz: (1/100) [56 e^-4 + 50 (100/80 - 1) e^-1] = 0.0562; alpha = v/22 below 22 m/s."""
    K = en.K_annex_c(50.0, 20.0, 5.0)
    assert K == pytest.approx(0.25)
    assert en.phi_prime(K) == pytest.approx(0.25 / (1 - 0.25 + 0.25**4))
    assert en.phi_prime(0.8) == 1.325
    expected = (56 * np.exp(-4) + 50 * 0.25 * np.exp(-1)) / 100
    assert en.phi_double_prime(80.0, 20.0, 5.0) == pytest.approx(expected)
    assert en.phi_double_prime(11.0, 20.0, 5.0) == pytest.approx(expected / 2)
    assert en.phi_double_prime(80.0, 40.0, 0.5) == 0.0  # negative bracket clipped to zero
