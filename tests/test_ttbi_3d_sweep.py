"""The 3D crossings in the sweep: the running-safety envelope over realisations, the step-check and
lift-off gaps that keep unconverged or undefined maxima from a PASS, and a crossing that leaves the
model's range recorded instead of ending the run."""

import types

import numpy as np
import pytest

from eurocheck.ttbi.outputs import STEP_CHECK_TOLERANCE, convergence_gaps, lift_off_gaps, step_check_note
from eurocheck.ttbi.running_safety import Governing, RunningSafety
from eurocheck.ttbi.safety_envelope import SAFETY_QUANTITIES, SafetyEnvelopeBuilder


def _maxima(nadal: float, wheel: int = 3, lateral: float = 0.1, flange: bool = False):
    """A Crossing3DMaxima stand-in with the fields the envelope reads."""
    g = Governing(nadal, wheel, 0.5)
    safety = RunningSafety(*(g for _ in SAFETY_QUANTITIES))
    governing = tuple(
        types.SimpleNamespace(quantity=q, value=nadal, wheel=wheel, side="right" if q in ("nadal", "unloading", "derailment") else "", name="wheelset 2", position=4.0)
        for q in SAFETY_QUANTITIES
    )
    return types.SimpleNamespace(
        safety=safety,
        governing=governing,
        governing_wheel=lambda q: next(x for x in governing if x.quantity == q),
        carbody_lateral_acceleration=lateral,
        deck_lateral_acceleration=np.array([0.2, 0.3]),
        wheelset_lateral_max=np.array([0.001, 0.003]),
        flange_contact=flange,
    )


def test_envelope_keeps_the_larger_value_its_realisation_and_wheel_and_leaves_nan_out():
    builder = SafetyEnvelopeBuilder(2)
    builder.take(0, 0, _maxima(0.3))
    builder.take(0, 1, _maxima(0.5, flange=True))
    builder.take(0, 2, _maxima(0.5))  # equal: the first realisation keeps it
    builder.take(1, 0, _maxima(float("nan")))  # Y/Q undefined everywhere (lifted wheels)
    envelope = builder.assemble()
    assert envelope.values["nadal"][0] == 0.5 and envelope.realisation["nadal"][0] == 1
    assert envelope.where["nadal"][0] == "wheelset 2, right wheel at x = 4.0 m"
    assert envelope.where["guiding_force_sum"][0] == "wheelset 2 at x = 4.0 m"
    assert np.isnan(envelope.values["nadal"][1])
    assert envelope.values["wheelset_lateral_offset"][0] == pytest.approx(0.003)
    assert envelope.flange_contact.tolist() == [True, False]


def test_a_step_check_change_above_the_tolerance_is_a_gap_of_that_quantity_only():
    check = {
        "time_step_s": 1.2e-4, "train": "HSLM-A3", "speed_kmh": 390.0,
        "relative_changes": {"nadal_index": 0.16, "deck_acceleration_z": 0.5 * STEP_CHECK_TOLERANCE},
    }  # fmt: skip
    gaps = convergence_gaps(check)
    assert set(gaps) == {"nadal_index"} and "16.0 %" in gaps["nadal_index"] and "not converged" in gaps["nadal_index"]
    assert convergence_gaps(None) == {} and convergence_gaps({"relative_change": 0.5}) == {}  # the vertical check has no per-quantity changes


def test_the_step_check_note_names_the_quantities_that_moved():
    """The 3D check: the note names each quantity above the tolerance, largest first, and how far
    the others moved at most; the vertical check (one change for all) keeps its overall note;
    nothing above the tolerance, no note."""
    check = {
        "time_step_s": 1e-4, "train": "HSLM-A5", "speed_kmh": 360.0, "relative_change": 0.0355,
        "relative_changes": {"guiding_force_rms": 0.0355, "nadal_index": 0.0012, "deck_acceleration_z": 0.0004},
    }  # fmt: skip
    note = step_check_note(check)
    assert note.startswith("halving the TTBI time step moved guiding_force_rms by 3.55 % (more than 1 %)")
    assert "the checks on it are NOT EVALUATED" in note and note.endswith("every other governing maximum moved by at most 0.12 %")
    assert "the results are not converged" not in note
    two = dict(check, relative_changes={"nadal_index": 0.02, "guiding_force_rms": 0.0355})
    assert "moved guiding_force_rms by 3.55 %, nadal_index by 2.00 %" in step_check_note(two) and "every other" not in step_check_note(two)
    assert "the checks on them" in step_check_note(two)
    vertical = {"relative_change": 0.034}
    assert step_check_note(vertical) == "halving the TTBI time step moved the governing maxima by 3.40 % (more than 1 %): the results are not converged in time"
    assert step_check_note(dict(check, relative_change=0.009)) is None and step_check_note(None) is None


def test_a_lift_off_over_the_deck_is_a_gap_of_the_quotients_in_3d_only():
    response = types.SimpleNamespace(train=types.SimpleNamespace(name="T"), sweep=types.SimpleNamespace(speeds=np.array([100.0, 110.0])), ttbi=types.SimpleNamespace(lift_off=np.array([False, True])))
    three_d = types.SimpleNamespace(ttbi=types.SimpleNamespace(model="3d"))
    gaps = lift_off_gaps(three_d, [response])
    assert set(gaps) == {"nadal_index", "derailment_coefficient"} and "396 km/h" in gaps["nadal_index"]
    assert lift_off_gaps(types.SimpleNamespace(ttbi=types.SimpleNamespace(model="vertical")), [response]) == {}
    response.ttbi.lift_off[:] = False
    assert lift_off_gaps(three_d, [response]) == {}


def test_each_gap_names_the_crossing_and_step_that_showed_it():
    """With several crossings step-checked (deck acceleration, unloading, Nadal, ...), a quantity's gap
    names the crossing where its own change was largest, with that crossing's seed and step."""
    check = {
        "time_step_s": 1.2e-4, "train": "HSLM-A3", "speed_kmh": 390.0,
        "relative_changes": {"nadal_index": 0.032, "guiding_force_rms": 0.04},
        "where": {
            "nadal_index": {"train": "HSLM-A3", "speed_kmh": 400.0, "seed": 2, "time_step_s": 9.3e-5},
            "guiding_force_rms": {"train": "HSLM-A3", "speed_kmh": 390.0, "seed": 1, "time_step_s": 1.2e-4},
        },
    }  # fmt: skip
    gaps = convergence_gaps(check)
    assert "400 km/h, profile seed 2" in gaps["nadal_index"] and "(93 us)" in gaps["nadal_index"]
    assert "390 km/h, profile seed 1" in gaps["guiding_force_rms"] and "(120 us)" in gaps["guiding_force_rms"]
