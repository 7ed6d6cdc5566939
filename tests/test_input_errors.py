"""Every user mistake gives one clear message (file, key, expected, found) and exit status 2."""

import subprocess
import sys

import pytest

from eurocheck.config.loader import load
from eurocheck.errors import InputError
from conftest import MINIMAL


def _problems(write_toml, text):
    path = write_toml(text)
    with pytest.raises(InputError) as info:
        load(path)
    return path, info.value.problems


@pytest.mark.parametrize(
    "change, key, expected, found",
    [
        (('span = "20 m"', 'span = "15 kg"'), "bridge.span", "a length such as '20 m'", "'15 kg', which is a mass"),
        (('span = "20 m"', "span = 20"), "bridge.span", "a length", "not a quantity string"),
        (('span = "20 m"', 'span = "20"'), "bridge.span", "a length", "a number without a unit"),
        (('span = "20 m"', 'span = "-20 m"'), "bridge.span", "a positive value", "'-20 m'"),
        (('span = "20 m"\n', ""), "bridge.span", "a length such as '20 m'", "the key is missing"),
        (('span = "20 m"', 'span = "20 m"\nspan_length = "3 m"'), "bridge.span_length", "one of the keys type, span", "unknown key 'span_length'"),
        (('"prestressed_concrete"', '"concrete"'), "bridge.material", "'steel', 'composite'", "'concrete'"),
        (('natural_frequency = "5 Hz"', 'natural_frequency = "5 Hz"\nbending_stiffness = "65 GN*m^2"'), "bridge", "exactly one of", "both"),
        (('natural_frequency = "5 Hz"\n', ""), "bridge", "exactly one of", "neither"),
        (('natural_frequency = "5 Hz"', 'natural_frequency = "5 m/s"'), "bridge.natural_frequency", "a frequency", "which is a speed"),
        (('damping = "1 %"', 'damping = "1"'), "bridge.damping", "below 20 %", "= 100 %"),
        (('use = ["HSLM-A1"]', 'use = ["HSLM-A11"]'), "trains.use[0]", "a train of the catalogue", "'HSLM-A11'"),
        (('speed_min = "200 km/h"', 'speed_min = "320 km/h"'), "analysis.speed_min", "speed_min <= speed_max", "the speed range is empty"),
        (('speed_step = "10 km/h"', 'speed_step = "0 km/h"'), "analysis.speed_step", "a positive value", "'0 km/h'"),
        (('method = "moving_load"', 'method = "moving_load"\nmodes = 0'), "analysis.modes", "greater than or equal to 1", "0"),
        (('method = "moving_load"', 'method = "moving_load"\noutput_points = ["25 m"]'), "analysis.output_points[0]", "strictly inside the span", "25.00 m"),
        (('type = "ballasted"', 'type = "gravel"'), "track.type", "'ballasted'", "'gravel'"),
        (('max_speed = "300 km/h"', 'max_speed = "300 kN"'), "line.max_speed", "a speed such as", "which is a force"),
        (('use = ["HSLM-A1"]', 'use = []'), "trains", "at least one train", "no [[trains.custom]]"),
        (('use = ["HSLM-A1"]', 'use = ["HSLM-A1", "HSLM-A1"]'), "trains.use[1]", "each train named once", "'HSLM-A1' again"),
    ],
)
def test_user_mistakes(write_toml, change, key, expected, found):
    old, new = change
    assert old in MINIMAL
    path, problems = _problems(write_toml, MINIMAL.replace(old, new))
    assert len(problems) == 1
    problem = problems[0]
    assert problem.file == str(path)
    assert problem.key == key
    assert expected in problem.expected
    assert found in problem.found


def test_custom_train_axle_of_wrong_dimension(write_toml):
    text = MINIMAL + '[[trains.custom]]\nname = "pair"\naxles = [["0 m", "170 kN"], ["3 m", "170 m"]]\n'
    _, problems = _problems(write_toml, text)
    assert [(p.key, p.expected) for p in problems] == [("trains.custom[0].axles[1][1]", "a force such as '170 kN'")]


def test_custom_train_named_like_a_catalogue_train(write_toml):
    text = MINIMAL + '[[trains.custom]]\nname = "HSLM-A1"\naxles = [["0 m", "170 kN"]]\n'
    _, problems = _problems(write_toml, text)
    assert problems[0].key == "trains.custom[0].name"


def test_several_mistakes_are_all_reported(write_toml):
    text = MINIMAL.replace('span = "20 m"', 'span = "15 kg"').replace('"ballasted"', '"gravel"')
    _, problems = _problems(write_toml, text)
    assert {p.key for p in problems} == {"bridge.span", "track.type"}


def test_toml_syntax_error(write_toml):
    _, problems = _problems(write_toml, MINIMAL.replace("[line]", "[line"))
    assert problems[0].expected == "valid TOML" and "line" in problems[0].found


def test_missing_file(tmp_path):
    with pytest.raises(InputError) as info:
        load(tmp_path / "nope.toml")
    assert "readable" in info.value.problems[0].expected


def test_cli_exit_status_2_without_traceback(write_toml):
    path = write_toml(MINIMAL.replace('span = "20 m"', 'span = "15 kg"'))
    run = subprocess.run([sys.executable, "-m", "eurocheck", str(path), "--no-pdf"], capture_output=True, text=True)
    assert run.returncode == 2
    assert "Traceback" not in run.stderr
    assert f"{path}: [bridge.span] expected a length such as '20 m'; found '15 kg', which is a mass" in " ".join(run.stderr.split())


def test_defaults_are_recorded(write_toml):
    case = load(write_toml(MINIMAL))
    defaults = {s.key for s in case.defaults_applied}
    assert {"track.maintenance", "line.classification_factor", "analysis.modes", "analysis.output_points"} <= defaults
    assert "bridge.damping" not in defaults and "analysis.speed_min" not in defaults
    full = load(write_toml(MINIMAL.replace('damping = "1 %"\n', "").replace('speed_min = "200 km/h"\n', "")))
    notes = {s.key: s for s in full.defaults_applied}
    assert "Table 6.6" in notes["bridge.damping"].note
    assert notes["analysis.speed_min"].text == "144.0 km/h"  # 40 m/s, EN 1991-2 6.4.6.2(1)


def test_speed_grid_includes_both_ends(write_toml):
    case = load(write_toml(MINIMAL.replace('speed_max = "300 km/h"', 'speed_max = "305 km/h"')))
    kmh = case.speeds() * 3.6
    assert kmh[0] == pytest.approx(200.0) and kmh[-1] == pytest.approx(305.0)
    assert kmh[-2] == pytest.approx(300.0)
