"""ttbi.model = "3d" and [ttbi.wheel_rail] in bridge.toml: what the 3D model cannot run yet is
refused through the command line (exit status 2, the key named), every default is recorded, and a
valid 3D input loads into the WheelRailSpec of eurocheck.ttbi.model3d."""

import math
import subprocess
import sys

import pytest

from eurocheck.config.loader import load
from eurocheck.errors import InputError
from conftest import MINIMAL

TTBI_3D = MINIMAL.replace('method = "moving_load"', 'method = "ttbi"') + '[ttbi]\nmodel = "3d"\n'
VERTICAL_CAR = (
    '[[ttbi.cars]]\nname = "flat cars"\ncar_length = "25 m"\nbogie_distance = "17.5 m"\nwheelbase = "2.5 m"\n'
    'carbody_mass = "40 t"\ncarbody_pitch_inertia = "1.8e6 kg*m^2"\nbogie_mass = "3 t"\nbogie_pitch_inertia = "3000 kg*m^2"\n'
    'wheelset_mass = "1.8 t"\nprimary_stiffness = "1.2 MN/m"\nprimary_damping = "20 kN*s/m"\nsecondary_stiffness = "0.6 MN/m"\n'
    'secondary_damping = "40 kN*s/m"\n'
)
SPRUNG_MASS = '[[ttbi.vehicles]]\nname = "one"\nsprung_mass = "40 t"\nstiffness = "1 MN/m"\ndamping = "10 kN*s/m"\n'
NO_TRAINS = ('use = ["HSLM-A1"]', "use = []")


def _problems(write_toml, text: str):
    path = write_toml(text)
    with pytest.raises(InputError) as info:
        load(path)
    return path, info.value.problems


def _cli(path) -> str:
    run = subprocess.run([sys.executable, "-m", "eurocheck", str(path), "--no-pdf"], capture_output=True, text=True)
    assert run.returncode == 2, run.stderr
    assert "Traceback" not in run.stderr
    return " ".join(run.stderr.split())


# (bridge.toml text, key, a part of expected, a part of found)
CLI_CASES = [
    (TTBI_3D + '[ttbi.track]\nballast_lateral_stiffness_per_support = "-5 MN/m"\n', "ttbi.track.ballast_lateral_stiffness_per_support", "a spring stiffness between 1 kN/m and 100 GN/m", "'-5 MN/m' (= -5000 kN/m)"),
    (TTBI_3D + 'contact = "rigid"\n', "ttbi.contact", "'hertz' with model = '3d'", "'rigid'"),
    (TTBI_3D.replace('use = ["HSLM-A1"]', 'use = ["Eurostar-coaches-8"]'), "trains.use[0]", "HSLM-A1 ... HSLM-A10, Gondola-18-100-empty-23, or [[ttbi.cars]] with the 3D keys", "'Eurostar-coaches-8', a vertical-plane vehicle"),
    (TTBI_3D.replace(*NO_TRAINS) + SPRUNG_MASS, "ttbi.vehicles[0]", "3D vehicles for model = '3d'", "a sprung-mass train"),
    (TTBI_3D.replace(*NO_TRAINS) + VERTICAL_CAR, "ttbi.cars[0]", "carbody_roll_inertia, carbody_yaw_inertia", "'flat cars', a vertical-plane car"),
    (TTBI_3D + '[ttbi.wheel_rail]\nwheel = "worn.csv"\n', "ttbi.wheel_rail.wheel", "a header row naming the columns with units, e.g. 'y [m], r [m]'", "worn.csv: [ttbi.wheel_rail.wheel]"),
    (TTBI_3D.replace('model = "3d"', 'model = "vertical"') + '[ttbi.wheel_rail]\nwheel = "conical"\n', "ttbi.wheel_rail", "only with ttbi.model = '3d'", "with model = 'vertical'"),
]  # fmt: skip


@pytest.mark.parametrize("text, key, expected, found", CLI_CASES, ids=[f"{c[1]}-{i}" for i, c in enumerate(CLI_CASES)])
def test_3d_input_mistakes_through_the_command_line(write_toml, text, key, expected, found):
    path = write_toml(text)
    (path.parent / "worn.csv").write_text("# no header, only numbers\n-0.05, 0.48\n0.0, 0.46\n", encoding="utf-8")
    message = _cli(path)
    assert f"[{key}] expected" in message
    assert expected in message and found in message


def test_each_mistake_is_one_problem_on_its_key(write_toml):
    """The loader's view of the command-line cases: exactly one problem each, on the key named."""
    for text, key, _, _ in CLI_CASES:
        path = write_toml(text)
        (path.parent / "worn.csv").write_text("-0.05, 0.48\n0.0, 0.46\n", encoding="utf-8")
        with pytest.raises(InputError) as info:
            load(path)
        assert [p.key for p in info.value.problems] == [key], text


@pytest.mark.parametrize(
    "table, key, expected, found",
    [
        ('conicity = 0.05\n', "ttbi.wheel_rail.conicity", "unless wheel = 'conical'", "wheel = 'S1002'"),
        ('wheel = "conical"\nflange_angle = "75"\n', "ttbi.wheel_rail.flange_angle", "between 30 deg and 89 deg", "'75'"),
        ('saturation = "polach"\n', "ttbi.wheel_rail.saturation", "'shen-hedrick-elkins'", "'polach'"),
        ('rail_inclination = "1/40"\n', "ttbi.wheel_rail.rail_inclination", "a ratio such as '1:40'", "'1/40'"),
        ('gauge = "1000 mm"\n', "ttbi.wheel_rail.back_to_back", "below the gauge", "gauge = 1000 mm"),
        ('friction = 0\n', "ttbi.wheel_rail.friction", "greater than 0", "0"),
        ('rail = "uic60.csv"\n', "ttbi.wheel_rail.rail", "'60E1' or 'crown', or a CSV file", "'uic60.csv': no such file"),
        ('wheel = "s1002"\n', "ttbi.wheel_rail.wheel", "'S1002' or 'conical', or a CSV file", "'s1002': no such file"),
    ],
)
def test_wheel_rail_mistakes(write_toml, table, key, expected, found):
    path, problems = _problems(write_toml, TTBI_3D + "[ttbi.wheel_rail]\n" + table)
    assert [p.key for p in problems] == [key]
    assert expected in problems[0].expected and found in problems[0].found


def test_both_conical_keys_with_a_profiled_wheel_are_reported(write_toml):
    _, problems = _problems(write_toml, TTBI_3D + '[ttbi.wheel_rail]\nconicity = 0.05\nflange_angle = "75 deg"\n')
    assert [p.key for p in problems] == ["ttbi.wheel_rail.conicity", "ttbi.wheel_rail.flange_angle"]


def test_profile_of_too_few_points_names_its_file(write_toml):
    path = write_toml(TTBI_3D + '[ttbi.wheel_rail]\nrail = "head.csv"\n')
    (path.parent / "head.csv").write_text("y [mm], z [mm]\n-10, -0.2\n0, 0\n10, -0.2\n", encoding="utf-8")
    with pytest.raises(InputError) as info:
        load(path)
    [problem] = info.value.problems
    assert (problem.file, problem.key) == (str(path.parent / "head.csv"), "ttbi.wheel_rail.rail")
    assert "at least 4 points" in problem.expected


def test_defaults_are_recorded_with_their_sources(write_toml):
    case = load(write_toml(TTBI_3D))
    defaults = {s.key: s for s in case.defaults_applied}
    for name in ("wheel", "rail", "rail_inclination", "gauge", "back_to_back", "friction", "saturation"):
        assert f"ttbi.wheel_rail.{name}" in defaults, name
    assert "[assumed]" in defaults["ttbi.wheel_rail.friction"].note and defaults["ttbi.wheel_rail.friction"].text == "0.3"
    assert "seed 002" in defaults["ttbi.wheel_rail.gauge"].note
    assert "ttbi.model" not in defaults  # given
    assert "ttbi.wheel_rail.conicity" not in {s.key for s in case.settings}  # S1002: the profile gives it
    spec = case.wheel_rail
    assert (spec.wheel, spec.rail, spec.gauge, spec.back_to_back, spec.mu) == ("S1002", "60E1", 1.435, 1.360, 0.3)
    assert spec.rail_inclination == pytest.approx(math.atan(1 / 40), rel=1e-12)


def test_vertical_model_is_the_recorded_default_and_has_no_spec(write_toml):
    case = load(write_toml(MINIMAL.replace('method = "moving_load"', 'method = "ttbi"')))
    model = next(s for s in case.settings if s.key == "ttbi.model")
    assert (model.text, model.origin) == ("vertical", "default")
    assert case.wheel_rail is None and case.ttbi.model == "vertical"


def test_valid_conical_3d_input_loads(write_toml):
    """Seed 001's worn wheel (section 2.7: 75 deg flange) as a cone, on the crown rail, 1:20."""
    table = '[ttbi.wheel_rail]\nwheel = "conical"\nconicity = "1:20"\nflange_angle = "75 deg"\nrail = "crown"\nrail_inclination = 0.05\ngauge = "1520 mm"\nback_to_back = "1440 mm"\nfriction = 0.4\n'
    case = load(write_toml(TTBI_3D.replace('use = ["HSLM-A1"]', 'use = ["Gondola-18-100-empty-23"]') + table))
    spec = case.wheel_rail
    assert (spec.wheel, spec.rail, spec.mu) == ("conical", "crown", 0.4)
    assert spec.conicity == pytest.approx(0.05) and spec.flange_angle == pytest.approx(math.radians(75.0))
    assert spec.rail_inclination == pytest.approx(math.atan(0.05)) and (spec.gauge, spec.back_to_back) == pytest.approx((1.520, 1.440))
    notes = {s.key: s for s in case.settings}
    assert notes["ttbi.wheel_rail.flange_angle"].origin == "input" and notes["ttbi.wheel_rail.flange_angle"].text == "75 deg"
    assert notes["ttbi.wheel_rail.conicity"].text.startswith("1:20")


def test_csv_profiles_load_with_their_resolved_paths(write_toml):
    """A wheel CSV in millimetres reaches the spec as an absolute path that model3d reads back."""
    from eurocheck.ttbi.model3d import wheel_profile

    path = write_toml(TTBI_3D + '[ttbi.wheel_rail]\nwheel = "wheel.csv"\n')
    rows = "\n".join(f"{y}, {460 - 0.025 * y}" for y in range(-40, 61, 5))
    (path.parent / "wheel.csv").write_text("y [mm], r [mm]\n" + rows + "\n", encoding="utf-8")
    case = load(path)
    assert case.wheel_rail.wheel == str((path.parent / "wheel.csv").resolve())
    assert (path.parent / "wheel.csv").resolve() in case.input_files
    profile = wheel_profile(case.wheel_rail, 0.46)
    assert float(profile(0.0)) == pytest.approx(0.460, abs=1e-12) and float(profile(0.04)) == pytest.approx(0.459, abs=1e-12)
