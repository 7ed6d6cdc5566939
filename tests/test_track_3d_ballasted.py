"""The 3D model's two-rail ballasted track (eurocheck.ttbi.track3d, _track_kernel3d): each rail on
its pads, half a rigid sleeper under each rail seat (bounce and roll), a ballast block under it on
the sub-ballast, the sleeper's sway on the ballast's lateral support; Zhai, Wang & Lin (2004) for
the vertical values (shared/domain/models.md, the 'ballasted' preset), the lateral values of
track.ballasted_zhai [verify / assumed]. Bridge: the InBridge4EU D5.1 25 m slab bridge (seed 002,
Table 1; examples/d51-slab-25m-ttbi), HSLM-A3 in 3D (seed 002, Tables 6-10); and a single wheelset pushing
the slab and the ballasted track laterally into a sine-mode deck."""

import dataclasses
from pathlib import Path

import numpy as np
import pytest

from eurocheck.bridges.build import build_bridge
from eurocheck.config.loader import load
from eurocheck.ttbi.model3d import Model3DError, WheelRailSpec, setup_3d
from eurocheck.ttbi.track import RAIL_60KG_LATERAL_I, ballasted_zhai, ballastless_d51
from eurocheck.ttbi.track3d import static_track_3d, track_3d
from test_track_3d import _winkler_peak, flat_tread_runs, symmetric_smooth_run
from test_ttbi_3d_kernel import pushed_wheelset_on_a_sine_deck

EXAMPLE = Path(__file__).resolve().parent.parent / "examples" / "d51-slab-25m-ttbi" / "bridge.toml"
APPROACH = 10.0  # [m]: the first wheelsets reach the deck within 0.1 s


@pytest.fixture(scope="module")
def case():
    case = load(EXAMPLE)
    return case, build_bridge(case, case.damping)[0].as_modal(), case.vehicles[0]


def _series(*k: float) -> float:
    return 1.0 / sum(1.0 / v for v in k)


def test_static_point_loads_against_the_winkler_beam_on_the_layers_in_series():
    """Far from the deck and the ends, no vehicle, the preset's values (Zhai, Wang & Lin 2004 per
    rail seat: pad 6.5e7, ballast 137.75e6, sub-ballast 77.5e6 N/m; rail E 2.059e11 Pa, I 3.217e-5
    m4; sleepers at 0.6 m): a 100 kN vertical load on the right rail at a sleeper deflects it as
    the Winkler beam (Hetenyi 1946, w0 = P beta / (2 k)) on the three layers in series within 3 %,
    and leaves the left rail where it was (each rail seat has its own half sleeper and ballast
    block). 50 kN lateral on each rail (the same direction) at one sleeper: each rail as the
    Winkler beam of EI_z = 2.059e11 Pa x 5.24e-6 m4 on its lateral fasteners (1.5e7 N/m) in series
    with half the sleeper's lateral support (50 MN/m per sleeper), within 3 %; the sleeper sways."""
    model = ballasted_zhai()
    track = track_3d(model, -200.0, -50.0, 25.0)
    n = track.n
    x = float(track.x[n // 2])
    P = 50e3
    w, _ = static_track_3d(track, np.array([x]), np.array([0.0, 2 * P]), np.array([P, P]))
    k_vertical = _series(6.5e7, 137.75e6, 77.5e6)
    assert w[n : 2 * n].max() == pytest.approx(_winkler_peak(2 * P, k_vertical, 0.6, 2.059e11 * 3.217e-5), rel=0.03)
    assert np.abs(w[:n]).max() < 1e-12
    k_lateral = _series(1.5e7, 0.5 * 50e6)
    peak = _winkler_peak(P, k_lateral, 0.6, 2.059e11 * RAIL_60KG_LATERAL_I)
    for side in range(2):
        assert w[(2 + side) * n : (3 + side) * n].max() == pytest.approx(peak, rel=0.03)
    sleeper = w[8 * n : 9 * n]
    assert sleeper.max() == pytest.approx(peak * k_lateral / (0.5 * 50e6), rel=0.05)  # its share of the series deflection


@pytest.mark.parametrize("with_deck", [False, True], ids=["ballast-sprung-on-deck", "ballast-with-deck"])
def test_track_alone_reproduces_the_vertical_plane_ballasted_track_over_the_deck(case, with_deck):
    """Flat treads (no conicity, no creep, each wheel half the vertical model's Hertz constant), the
    track started at rest as the vertical model starts it, HSLM-A3 at 390 km/h from 10 m before
    the deck for 0.4 s (the first eight wheelsets on the deck): the 3D wheelset loads and the deck
    displacement equal the vertical-plane model's on the ballasted track (simulate.crossing: the
    vertical-plane train, both wheels of a wheelset mirrored, on the same two-rail track) to 1e-9,
    with the ballast sprung on the deck (the preset) and with it moving with the deck (seed 003's
    arrangement). (Until commit 3ad4e82 the reference was the vertical model's own whole-track
    kernel, which this comparison matched to 1e-9 too.)"""
    model = dataclasses.replace(ballasted_zhai(), ballast_moves_with_deck=with_deck)
    reference, result, wheelset = flat_tread_runs(case, model, APPROACH, 0.4)
    assert np.abs(wheelset - reference.wheel_forces).max() < 1e-9 * reference.wheel_forces.max()
    deflection = np.abs(reference.deck_displacement).max()
    assert deflection > 1e-3  # the wheelsets load the deck
    assert np.abs(result.deck_vertical - reference.deck_displacement).max() < 1e-9 * deflection


def test_every_lateral_output_is_zero_for_symmetric_smooth_input_on_ballast(case):
    """Straight smooth ballasted track, the symmetric HSLM-A3 and bridge, S1002/60E1 at 200 km/h:
    every lateral output zero to round-off while the first wheelsets cross the deck (issue 10,
    validation), though each wheel pushes its rail outwards."""
    symmetric_smooth_run(case, ballasted_zhai(), APPROACH)


def test_ballasted_track_without_the_ballast_lateral_stiffness_is_refused(case):
    """A ballasted track without the sleepers' lateral support is refused, naming it."""
    c, bridge, train = case
    bare = dataclasses.replace(ballasted_zhai(), ballast_lateral_k=0.0)
    with pytest.raises(Model3DError, match="ballast's lateral stiffness"):
        setup_3d(train, bridge, WheelRailSpec(), None, c.output_points, APPROACH, track=bare)


def test_ballasted_track_loads_with_the_3d_model_and_lists_its_assumed_lateral_values(write_toml):
    """bridge.toml with model = "3d" on the ballasted track: by name, the note of ttbi.track names
    the assumed lateral support of the sleepers; with a [ttbi.track] table, the value given
    replaces the preset's and those not given are listed as defaults marked [assumed] or with
    their source; the ballast's lateral key with the vertical-plane model is refused."""
    from conftest import MINIMAL

    from eurocheck.errors import InputError
    from eurocheck.ttbi.outputs import track_model

    text = MINIMAL.replace('method = "moving_load"', 'method = "ttbi"')
    plain = load(write_toml(text + '[ttbi]\nmodel = "3d"\ntrack = "ballasted"\n'))
    note = next(s for s in plain.settings if s.key == "ttbi.track").note
    assert "two rails" in note and "50 MN/m and 40 kN s/m per sleeper [assumed" in note
    table = '[ttbi.track]\nballast_lateral_stiffness_per_support = "30 MN/m"\n'
    case = load(write_toml(text + '[ttbi]\nmodel = "3d"\n' + table))
    defaults = {s.key: s for s in case.defaults_applied}
    assert "ttbi.track.ballast_lateral_stiffness_per_support" not in defaults
    assert "[assumed" in defaults["ttbi.track.ballast_lateral_damping_per_support"].note
    assert "Hindawi" in defaults["ttbi.track.lateral_pad_stiffness_per_support"].note
    model = track_model(case.ttbi.track)
    assert model.ballasted and model.ballast_lateral_k == pytest.approx(30e6) and model.ballast_lateral_c == pytest.approx(40e3)
    with pytest.raises(InputError) as info:
        load(write_toml(text + '[ttbi]\nmodel = "vertical"\n' + table))
    assert any(p.key == "ttbi.track.ballast_lateral_stiffness_per_support" and "ttbi.model = '3d'" in p.expected for p in info.value.problems)


def test_the_command_line_judges_running_safety_on_the_ballasted_two_rail_track(write_toml):
    """`eurocheck bridge.toml` with model = "3d" on the ballasted track (one 25 m car of
    tests/test_vehicles_3d.py, D5.1 alert-limit irregularities, 200 km/h, 60 m approaches for the
    100 m sliding rms, EN 14363 and the Messina coefficients with the axle load given): Nadal, the unloading per wheel, the sum of guiding forces,
    its instability rms and both Messina coefficients are PASS or FAIL (issue 10, "done when"), and
    the run's notes name the ballasted two-rail track with its assumed lateral support."""
    import json
    import subprocess
    import sys

    from conftest import MINIMAL
    from test_vehicles_3d import CAR_3D_TOML, CAR_TOML

    text = (
        MINIMAL.replace('method = "moving_load"', 'method = "ttbi"').replace('use = ["HSLM-A1"]', "use = []")
        .replace('speed_max = "300 km/h"', 'speed_max = "200 km/h"').replace('max_speed = "250 km/h"', 'max_speed = "160 km/h"')
        + '[ttbi]\nmodel = "3d"\ntrack = "ballasted"\nirregularity = "d51-alert-limit"\nrealisations = 1\nseed = 3\napproach = "60 m"\n'
        + '[rules]\nsets = ["EN14363", "Messina-runnability"]\n[rules.inputs]\naxle_load = "170 kN"\nguiding_alpha = 1\n'
        + CAR_TOML + CAR_3D_TOML
    )  # fmt: skip
    path = write_toml(text)
    run = subprocess.run([sys.executable, "-m", "eurocheck", str(path), "--no-pdf", "--json", str(path.parent / "r.json")], capture_output=True, text=True)
    assert run.returncode in (0, 1), run.stderr
    result = json.loads((path.parent / "r.json").read_text())
    status = {c["id"]: c["status"] for c in result["checks"]}
    running_safety = ["EN14363.nadal", "EN14363.unloading", "EN14363.guiding-force", "EN14363.instability", "Messina.overturning", "Messina.derailment"]
    assert {status[i] for i in running_safety} <= {"PASS", "FAIL"}, status
    notes = " ".join(result["notes"])
    assert "on sleepers (rigid in bounce, roll and sway" in notes and "50 MN/m [assumed], 40 kN s/m [assumed] per sleeper" in notes


@pytest.mark.parametrize(
    "model, with_deck", [("ballastless", False), ("ballasted", False), ("ballasted", True)], ids=["slab", "ballast sprung on the deck", "ballast moving with the deck"]
)
def test_the_track_carries_a_lateral_wheel_force_into_the_deck(model, with_deck):
    """A frictionless wheelset pushed right against its flange (40 kN, 100 kN load) crawling at
    20 m/s onto a 25 m span with one vertical and one lateral sine mode (10 and 12 Hz, 20 %
    damping so that the entry transient has decayed), as tests/test_ttbi_3d_kernel.py's rigid-rail
    case (pushed_wheelset_on_a_sine_deck) but on the two-rail track: on the slab through the
    lateral fasteners, on ballast through the fasteners, the sleepers' sway and the ballast's
    lateral support. With the wheelset at
    midspan the deck's lateral and vertical deflections are the static modal responses, the push
    times phi_l(L/2)^2 / omega_l^2 and the load times phi_v(L/2)^2 / omega_v^2 (mass-normalised
    sine modes; the track's spreading leaves the phi-weighted load unchanged: the foundation
    reaction of a Winkler beam under a point load has no second moment, Hetenyi 1946) within 0.5 %
    (measured: under 0.1 %; the loading's 0.4 Hz against 12 Hz adds 0.1 %)."""
    track = ballastless_d51() if model == "ballastless" else dataclasses.replace(ballasted_zhai(), ballast_moves_with_deck=with_deck)
    deflection, static = pushed_wheelset_on_a_sine_deck(20.0, 3.0, 0.2, track)
    assert deflection == pytest.approx(static, rel=0.005)
