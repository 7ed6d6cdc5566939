"""A TTBI sweep where some speeds hold no deck response (every crossing there failed, so that the
sweep's maxima are zeros, not responses) and others do: phi'_dyn, the report's dynamic columns,
the comparison's key responses and the envelope figures take the computed speeds only, and leave
the others out (a gap, never a zero); a deck held rigid (ttbi.bridge = "rigid") has none at all.
Synthetic sweeps: three speeds, two output points."""

import math
from types import SimpleNamespace

import numpy as np
import pytest

from eurocheck.analysis import TrainResponse, _ttbi_train_response
from eurocheck.compare import VARIANTS, Column, key_responses
from eurocheck.report import compare_context, context

SPEEDS = np.array([50.0, 60.0, 70.0])  # [m/s]
STATIC = np.array([1.0e-3, 2.0e-3])  # [m] per output point
#: the middle speed failed: its maxima are the sweep's zeros; the acceleration there would be the largest
ACCELERATION = np.array([[1.0, 2.0], [0.0, 0.0], [3.0, 1.5]])  # [m/s2]
DISPLACEMENT = np.array([[1.2e-3, 2.6e-3], [0.0, 0.0], [1.0e-3, 2.2e-3]])  # [m]


def _response(loaded, held: bool = False, displacement=DISPLACEMENT) -> TrainResponse:
    sweep = SimpleNamespace(speeds=SPEEDS, acceleration_max=ACCELERATION, displacement_max=displacement)
    result = SimpleNamespace(sweep=sweep, envelope=SimpleNamespace(loaded=np.array(loaded)))
    bridge = SimpleNamespace(train_static_maxima=lambda train, points, modal: STATIC)
    return _ttbi_train_response(bridge, SimpleNamespace(name="T"), result, np.array([5.0, 10.0]), held=held)


def _analysis(responses) -> SimpleNamespace:
    return SimpleNamespace(trains=responses, n0=5.0, damping=SimpleNamespace(ratio=0.01), lm71=SimpleNamespace(deflection=3e-3), phi_double_prime=0.05,
                           design_factor=lambda r: 1.0 + r.phi_dyn + 0.025)  # fmt: skip


def test_phi_dyn_takes_the_speeds_with_a_deck_response_only():
    """phi'_dyn = max |y_dyn| / y_stat - 1 over the computed speeds (2.6 / 2.0 at 50 km/h, point
    2); no computed speed, or the deck held rigid: NaN, not -1."""
    partial = _response([True, False, True])
    assert partial.phi_dyn == pytest.approx(0.3) and partial.phi_dyn_speed == 50.0
    np.testing.assert_array_equal(partial.speed_maxima("acceleration_max"), [2.0, np.nan, 3.0])
    # whatever the failed speed's row holds, it does not govern
    assert _response([True, False, True], displacement=DISPLACEMENT + [[0.0], [9e-3], [0.0]]).phi_dyn == pytest.approx(0.3)
    for none in (_response([False, False, False]), _response([True, True, True], held=True)):
        assert math.isnan(none.phi_dyn) and math.isnan(none.phi_dyn_speed)
        assert not none.deck_computed.any() and np.isnan(none.speed_maxima("displacement_max")).all()


def test_report_columns_and_key_responses_skip_the_failed_speed():
    """The dynamic columns name the largest computed value and its speed (3 m/s2 at 70 m/s); the
    envelope's peaks skip the failed speed; the comparison's key responses agree; with no deck
    response anywhere both say 'not computed' / None."""
    partial = _response([True, False, True])
    columns = context._dynamic_columns(_analysis([partial]), partial)
    assert columns["acc_max"].startswith("3") and columns["acc_speed"].startswith("252")
    assert columns["dis_max"].startswith("2.6") and columns["dis_speed"].startswith("180")
    assert context._envelope_peaks(SPEEDS, partial.speed_maxima("acceleration_max")) == [50.0, 70.0]
    keys = key_responses(Column("a", None, _analysis([partial]), (), ()))
    assert keys["deck_acceleration_max"] == 3.0 and keys["deck_acceleration_speed_kmh"] == pytest.approx(252.0)
    none = _response([False, False, False])
    assert context._dynamic_columns(_analysis([none]), none)["acc_max"] == "not computed"
    assert key_responses(Column("b", None, _analysis([none]), (), ()))["deck_displacement_max_m"] is None


def test_variant_envelope_leaves_the_failed_speed_a_gap():
    """The comparison of variants interpolates each train onto the union of the speeds: a failed
    speed stays a gap (np.interp carries its NaN), the computed ones keep their values, and a
    variant without any deck response is all gaps."""
    columns = [SimpleNamespace(name="partial", result=_analysis([_response([True, False, True])]), checks=()),
               SimpleNamespace(name="none", result=_analysis([_response([False, False, False])]), checks=())]  # fmt: skip
    curves = compare_context._envelope_figure(columns, VARIANTS).args[0]
    np.testing.assert_array_equal(curves[0][2], [2.0, np.nan, 3.0])
    assert np.isnan(curves[1][2]).all()
