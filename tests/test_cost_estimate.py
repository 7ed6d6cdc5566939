"""The cost bound (eurocheck.cost): every example is estimated well inside the budgets, and each
hostile input of issue 11 (a 0.001 km/h speed step over a wide range, a train at 1 km/h,
hundreds of elements per span on many spans, 100 000 axles) is refused before any solving,
naming the key to change; a raised budget lets a refused case through."""

import dataclasses

import numpy as np
import pytest
from conftest import EXAMPLES, MINIMAL

from eurocheck import cost
from eurocheck.config.loader import load, load_variants
from eurocheck.errors import InputError
from eurocheck.trains.axles import AxleTrain

#: The budgets hold every example with at least this margin (the issue asks for about 20).
MARGIN = 20.0
#: The 3D examples' work with at least this margin: the 3D step-halving check runs each distinct
#: crossing that governs one of ttbi.outputs.HALVING_CHECK_3D_KEYS (seven quantities) again at half
#: the step, and the bound counts min(7, crossings) of them at twice the longest crossing's steps:
#: on the 3D examples, with 6 and 9 crossings, that is up to as much again as their sweep (14 and 15 x
#: inside the budget; they ran 4 and 3 distinct crossings again, against 3 and 2 before the check took
#: in the guiding forces and the Messina coefficients).
MARGIN_3D_WORK = 12.0


@pytest.mark.parametrize("folder", EXAMPLES, ids=lambda p: p.name)
def test_examples_are_well_inside_the_budgets(folder):
    for case in load_variants(folder / "bridge.toml"):
        found = cost.enforce(case)
        margin = MARGIN_3D_WORK if case.method == "ttbi" and case.ttbi.model == "3d" else MARGIN
        assert found.work * margin <= cost.DEFAULT_WORK_BUDGET, (case.variant, found.summary)
        assert found.memory_bytes * MARGIN <= cost.DEFAULT_MEMORY_BUDGET, (case.variant, found.summary)
        assert found.summary.startswith("about ") and f"for {found.runs} runs" in found.summary


def test_the_estimate_counts_the_runs(write_toml):
    """MINIMAL: 200 to 300 km/h in 10 km/h steps is 11 speeds, plus the resonance refinement's
    REFINED_PEAKS x (2 x 10 + 1) speeds at 1 km/h, one train (HSLM-A1)."""
    case = load(write_toml(MINIMAL))
    assert cost.estimate(case).runs == 11 + cost.REFINED_PEAKS * 21
    plain = dataclasses.replace(case, resonance_refinement=False)
    assert cost.estimate(plain).runs == 11


def _refused(case, key: str) -> InputError:
    with pytest.raises(InputError) as caught:
        cost.enforce(case)
    problem = caught.value.problems[0]
    assert problem.key == key
    assert problem.file == str(case.path)
    assert "(raise it with --budget)" in problem.expected and problem.found.startswith("about ")
    cost.enforce(case, budget=1000.0)  # a raised budget lets it through
    return caught.value


def test_a_tiny_speed_step_over_a_wide_range_is_refused(write_toml):
    """0.001 km/h from 40 m/s to 400 km/h for the ten HSLM-A trains: 2.6 million runs."""
    case = load(
        write_toml(
            MINIMAL.replace(
                'use = ["HSLM-A1"]',
                'use = ["HSLM-A1", "HSLM-A2", "HSLM-A3", "HSLM-A4", "HSLM-A5", "HSLM-A6", "HSLM-A7", "HSLM-A8", "HSLM-A9", "HSLM-A10"]',
            )
        )
    )
    hostile = dataclasses.replace(case, speed_min=40.0, speed_max=400 / 3.6, speed_step=0.001 / 3.6)
    _refused(hostile, "analysis.speed_step")


def test_a_train_at_1_kmh_is_refused():
    """The coupled (TTBI) sweep of scb-15-ttbi at 1 km/h: some 1e8 time steps of the coupled
    integration on the track model (the loader itself refuses speeds below 10 km/h; the estimate
    holds whatever Case it is given)."""
    case = load(EXAMPLES[[p.name for p in EXAMPLES].index("scb-15-ttbi")] / "bridge.toml")
    _refused(dataclasses.replace(case, speed_min=1 / 3.6, speed_max=1 / 3.6), "analysis.speed_min")


def test_hundreds_of_elements_per_span_on_many_spans_are_refused():
    """continuous-2x28m stretched to 20 spans with 500 elements each: a dense eigenproblem on
    20 000 DOFs (2.4e14 operations, 19 GB)."""
    case = load(EXAMPLES[[p.name for p in EXAMPLES].index("continuous-2x28m")] / "bridge.toml")
    sections = tuple(dataclasses.replace(s, end=560.0) if s.end == 56.0 else s for s in case.sections)
    hostile = dataclasses.replace(case, spans=(28.0,) * 20, elements_per_span=500, sections=sections)
    _refused(hostile, "bridge.elements_per_span")


def test_a_hundred_thousand_axles_are_refused(write_toml):
    case = load(write_toml(MINIMAL))
    train = AxleTrain("long", 2.5 * np.arange(100_000), np.full(100_000, 170e3), source="custom train in bridge.toml")
    _refused(dataclasses.replace(case, trains=(train,)), "trains.custom")


def test_the_slow_speed_drives_the_estimate(write_toml):
    """Halving the speed of a single-speed run doubles its samples (route / v / dt)."""
    case = load(write_toml(MINIMAL))
    at = lambda v: (
        cost.estimate(dataclasses.replace(case, speed_min=v / 3.6, speed_max=v / 3.6, resonance_refinement=False)).samples
    )
    assert at(100.0) / at(200.0) == pytest.approx(2.0, rel=0.02)


@pytest.mark.parametrize("track", ["ballastless", "ballasted"])
def test_the_3d_track_step_follows_the_integrator_s(write_toml, track):
    """The estimate's step on the 3D two-rail track (cost._track_step_3d) against the step the
    crossing takes (ttbi.track3d.track_time_step_3d and the vehicle's time_step_3d) for the D5.1
    25 m slab bridge and HSLM-A3 at 20, 200 and 390 km/h, on the slab track and on the ballasted
    one: within 35 % (it sets the cost of slow crossings on the track, 10 times that of fast ones)."""
    from eurocheck.bridges.build import build_bridge
    from eurocheck.ttbi import track3d
    from eurocheck.ttbi.crossing3d import time_step_3d
    from eurocheck.ttbi.states3d import static_state_3d, static_wheel_loads
    from eurocheck.ttbi.model3d import setup_3d
    from eurocheck.ttbi.outputs import track_model
    from eurocheck.ttbi.simulate import crossing_time_step

    text = next(p for p in EXAMPLES if p.name == "d51-slab-25m-3d").joinpath("bridge.toml").read_text().replace('track = "none"', f'track = "{track}"')
    case = load(write_toml(text.replace('type = "ballastless"', f'type = "{track}"')))
    model, vehicle = track_model(case.ttbi.track), case.vehicles[0]
    setup = setup_3d(vehicle, build_bridge(case, case.damping)[0].as_modal(), case.wheel_rail, None, case.output_points, case.ttbi.approach)
    u = static_state_3d(setup.vehicle, setup.contact)
    Q0 = static_wheel_loads(setup.vehicle, setup.contact, u)
    track = track3d.track_3d(model, -200.0, 400.0, case.deck_length)
    vertical_rule = crossing_time_step(30.0, vehicle, False, model)
    for kmh in (20.0, 200.0, 390.0):
        v = kmh / 3.6
        taken = min(time_step_3d(setup.vehicle, setup.contact, v, Q0), track3d.track_time_step_3d(track, setup.contact, setup.vehicle, Q0, v))
        estimated = float(cost._track_step_3d(vertical_rule, model, np.array([v]))[0])
        assert estimated == pytest.approx(taken, rel=0.35), kmh


def test_the_3d_rigid_rail_step_follows_the_integrator_s_at_low_speed(write_toml):
    """The estimate's step on rigid rails against the step the crossing takes
    (ttbi.crossing3d.time_step_3d) for d51-slab-25m-3d's HSLM-A3 at 10, 20 and 390 km/h: within
    35 % (the wheelsets' creep damping f/V shortens it below about 40 km/h: 47 us at 10 km/h against
    126 us above)."""
    from eurocheck.bridges.build import build_bridge
    from eurocheck.ttbi.crossing3d import time_step_3d
    from eurocheck.ttbi.states3d import static_state_3d, static_wheel_loads
    from eurocheck.ttbi.model3d import setup_3d
    from eurocheck.ttbi.simulate import crossing_time_step

    case = load(next(p for p in EXAMPLES if p.name == "d51-slab-25m-3d") / "bridge.toml")
    vehicle = case.vehicles[0]
    setup = setup_3d(vehicle, build_bridge(case, case.damping)[0].as_modal(), case.wheel_rail, None, case.output_points, case.ttbi.approach)
    Q0 = static_wheel_loads(setup.vehicle, setup.contact, static_state_3d(setup.vehicle, setup.contact))
    vertical_rule = crossing_time_step(30.0, vehicle, False, None)
    for kmh in (10.0, 20.0, 390.0):
        v = kmh / 3.6
        estimated = float(cost._rigid_step_3d(vertical_rule, np.array([v]))[0])
        assert estimated == pytest.approx(time_step_3d(setup.vehicle, setup.contact, v, Q0), rel=0.35), kmh
