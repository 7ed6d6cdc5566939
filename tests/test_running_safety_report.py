"""The report's running-safety section of the 3D model (issue 10, item 6): every quantity with its
governing wheel, Nadal and the guiding forces against speed, and the governing wheel's Y/Q and Y
histories, drawn from the crossing that gave the largest Nadal quotient."""

import numpy as np
import pytest
from conftest import MINIMAL

from eurocheck import analysis
from eurocheck.checks import selection
from eurocheck.checks.evaluate import evaluate
from eurocheck.config.loader import load
from eurocheck.report import context as report_context
from eurocheck.report import method_text
from eurocheck.report import ttbi_context
from eurocheck.report.render import render_html
from eurocheck.ttbi.outcome3d import nadal_wheel_history
from eurocheck.ttbi.outputs import HALVING_CHECK_3D_KEYS
from eurocheck.ttbi.sweep import GOVERNED_SAFETY

CASE_3D = (
    MINIMAL.replace('method = "moving_load"', 'method = "ttbi"')
    .replace('speed_min = "200 km/h"', 'speed_min = "240 km/h"')
    .replace('speed_max = "300 km/h"', 'speed_max = "250 km/h"')
    + '[ttbi]\nmodel = "3d"\nirregularity = "d51-high-quality"\nrealisations = 2\nseed = 5\napproach = "30 m"\n'
    + '[ttbi.wheel_rail]\nwheel = "conical"\nconicity = "1:40"\nrail = "60E1"\n'
    + '[rules]\nsets = ["EN14363", "Messina-runnability"]\n[rules.inputs]\naxle_load = "170 kN"\nguiding_alpha = 1\n'
)


@pytest.fixture(scope="module")
def judged(tmp_path_factory):
    path = tmp_path_factory.mktemp("rs") / "bridge.toml"
    path.write_text(CASE_3D)
    case = load(path)
    result = analysis.run(case)
    checks = evaluate(selection.select(case), result)
    return result, checks


def test_the_governing_wheel_history_holds_the_envelope_maximum(judged):
    """The history plotted is the wheel and crossing of the largest Y/Q: its maximum while the
    wheel is on the deck equals the envelope's Nadal maximum (the same filter, the same mask)."""
    result, _ = judged
    safety = result.trains[0].ttbi.running_safety
    train, speed, _, view, _ = result.ttbi_governing["nadal"]
    history = nadal_wheel_history(view, result.bridge.deck_length)
    on_deck = (history.time >= 0.0) & (history.time <= history.deck_exit)
    assert np.nanmax(np.where(on_deck, history.nadal, np.nan)) == pytest.approx(np.nanmax(safety.values["nadal"]), rel=1e-12)
    i = int(np.nanargmax(safety.values["nadal"]))
    assert speed == result.trains[0].sweep.speeds[i] and train == "HSLM-A1"
    side = "left" if history.wheel % 2 == 0 else "right"
    assert f"{side} wheel" in safety.where["nadal"][i]


def test_the_report_lists_every_running_safety_quantity_and_draws_its_figures(judged):
    """One row per quantity of the 3D model plus the flange-contact row, each maximum with its
    speed and (for the wheel quantities) the governing wheel; the section and its four figures are
    in the HTML."""
    result, checks = judged
    context = report_context.build(result, checks, selection.select(result.case))
    rows = context["ttbi"]["safety_rows"]
    assert [r["quantity"] for r in rows] == [label for _, label, _, _ in ttbi_context.RUNNING_SAFETY_ROWS] + ["Flange contact on the deck"]
    nadal = rows[0]
    assert nadal["value"] == f"{np.nanmax(result.trains[0].ttbi.running_safety.values['nadal']):.3f}" and "wheel at x =" in nadal["where"]
    assert "km/h, seed 5" in nadal["at"]
    deck = next(r for r in rows if r["quantity"] == "Lateral deck acceleration")
    assert deck["value"] == "not computed" and "laterally rigid deck" in deck["where"]  # the span has no lateral bending stiffness
    figures = context["ttbi"]["figures"]
    assert {"nadal", "guiding", "nadal_history", "lateral_force_history"} <= figures.keys()
    # Prud'homme's limit (rule unit kN) on the kN axis: alpha (10 + P/3) = 10 + 170/3 kN
    assert figures["guiding"].kwargs["limit"] == pytest.approx(10 + 170 / 3, rel=1e-9)
    assert "wheelset" in figures["wheel_force"].args[3] and "wheel " in figures["wheel_force"].args[3]
    html = render_html(context)
    assert "4.2 Running safety and lateral response (3D model)" in html
    assert html.count('<img class="figure"') >= 6
    # section 3.3 and the limitations are the 3D model's (both said vertical plane and moving loads)
    assert "Coupled train-track-bridge interaction in three dimensions" in html and "in the vertical plane" not in html
    assert "3D coupled analysis: rigid bodies without a longitudinal freedom, and linear suspensions" in html and "Moving constant loads" not in html
    assert "the coupled crossing's output samples" in context["figures"]["deck_acceleration_z_history"].args[3]  # (it said "exact at the samples")


def test_the_limitations_follow_the_analysis_and_the_bridge():
    """Section 6 names what the analysis that ran leaves out: moving loads, the vertical-plane or the
    3D coupled model, and the bridge type's beam or imported modes (it was the moving-load, simple
    span text for every run)."""
    from types import SimpleNamespace

    def limits(method, model, bridge_type):
        return method_text.limitations(SimpleNamespace(method=method, ttbi=SimpleNamespace(model=model), bridge_type=bridge_type))

    assert limits("moving_load", None, "simply_supported")[:2] == [
        "Moving constant loads: no vehicle-bridge interaction other than the additional damping of EN 1991-2 6.4.6.3.1(4) where Table 6.6 damping is used; no track irregularities.",
        "Uniform simply supported Euler-Bernoulli beam (torsion, where given, St Venant's without warping); no shear deformation, rotary inertia or track-structure interaction.",
    ]
    vertical = limits("ttbi", "vertical", "continuous")
    assert vertical[0].startswith("Vertical-plane coupled analysis") and "Nadal quotient, the guiding forces" in vertical[0]
    assert vertical[1].startswith("Euler-Bernoulli beam of cubic finite elements")
    assert limits("ttbi", "3d", "modal")[1].startswith("The bridge is the imported modes or reduced model as given")


def test_the_vertical_model_has_no_running_safety_section(judged, write_toml):
    """A vertical-plane crossing has no lateral forces: no Y/Q history, no 3D section."""
    result, _ = judged
    _, _, _, view, _ = result.ttbi_governing["deck_acceleration"]
    import dataclasses

    assert nadal_wheel_history(dataclasses.replace(view, lateral_wheel_forces=None), result.bridge.deck_length) is None


def test_the_halving_check_runs_every_distinct_governing_crossing(judged):
    """The 3D step check runs again, at half the step, each distinct crossing that governs the deck
    acceleration, the unloading, Nadal, the guiding forces' sum or rms, or a Messina coefficient (a
    running-safety maximum from another speed or realisation than the deck's was not step-checked
    before), and keeps each quantity's largest change; the crossing at its own step is the
    sweep's, not a second run."""
    result, _ = judged
    found = result.ttbi_governing
    assert set(found) == set(HALVING_CHECK_3D_KEYS)
    distinct = {(found[k][0], found[k][1], found[k][2]) for k in HALVING_CHECK_3D_KEYS}
    assert len(distinct) >= 2  # the deck's crossing is seed 6's, the unloading's and Nadal's seed 5's
    for key in GOVERNED_SAFETY:  # each governing crossing holds its quantity's envelope maximum
        train, speed, realisation, view, _ = found[key]
        assert getattr(view.maxima_3d.safety, key).value == pytest.approx(np.nanmax(result.trains[0].ttbi.running_safety.values[key]), rel=1e-12)
    check = result.ttbi_step_check
    assert sorted((c["train"], round(c["speed_kmh"], 6)) for c in check["crossings"]) == sorted((t, round(v * 3.6, 6)) for t, v, _ in distinct)
    assert check["relative_change"] == max(check["relative_changes"].values())
    assert max(c["relative_change"] for c in check["crossings"]) == check["relative_change"]
    assert found["nadal"][3].maxima_3d is not None  # the sweep's maxima travel with the governing view
