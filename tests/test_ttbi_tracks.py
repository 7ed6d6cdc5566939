"""User-defined tracks ([ttbi.track]): presets as defaults, keys per rail / per support, approach
slabs at the deck ends, the ballast moving with the deck; checked against closed forms (beam on an
elastic foundation), the presets themselves and a published benchmark track (TTB-2D)."""

import dataclasses
import subprocess
import sys

import numpy as np
import pytest
from conftest import MINIMAL

from eurocheck.bridges.continuous import Section, continuous_bridge
from eurocheck.config import schema
from eurocheck.config.loader import load
from eurocheck.errors import InputError
from eurocheck.ttbi.outputs import track_model
from eurocheck.ttbi.simulate import crossing
from eurocheck.ttbi.track import TRACK_MODELS, mesh
from eurocheck.ttbi.track3d import R_Z_LEFT, rail_at, static_track_3d, track_3d
from eurocheck.ttbi.track_keys import TRACK_KEYS, user_track
from eurocheck.ttbi.vehicles import sprung_mass_train

L, EI, MASS = 25.0, 152e9, 33_100.0
TTBI = MINIMAL.replace('method = "moving_load"', 'method = "ttbi"')
PHYSICAL = [f.name for f in dataclasses.fields(TRACK_MODELS["ballasted"]()) if f.name not in ("name", "source")]


@pytest.fixture(scope="module")
def bridge():
    return continuous_bridge((L,), (Section(0.0, L, EI, MASS),), 0.01, n_modes=3)


@pytest.fixture(scope="module")
def vehicle():
    return sprung_mass_train("two masses", 30_000.0, 1.0e6, 2.0e4, 1500.0, [0.0, 12.0])


def _case(write_toml, table: str):
    return load(write_toml(TTBI + "\n[ttbi.track]\n" + table))


def _winkler_w0(Q: float, k_support: float, spacing: float, rail_EI: float) -> float:
    """Hetenyi (1946): a point load Q on an infinite beam EI on a Winkler foundation k_f = k / s:
    w0 = Q beta / (2 k_f), beta = (k_f / 4 EI)^(1/4) [m]."""
    k_f = k_support / spacing
    beta = (k_f / (4 * rail_EI)) ** 0.25
    return Q * beta / (2 * k_f)


def _series(*springs: float) -> float:
    return 1.0 / sum(1.0 / k for k in springs)


def test_schema_keys_are_the_track_keys():
    """Every key of [ttbi.track] in the schema is one of TRACK_KEYS' names (or preset /
    ballast_on_deck) and the other way round, and docs/input.md lists each of them."""
    from conftest import ROOT

    names = {n for key in TRACK_KEYS for n in key.names()} | {"preset", "ballast_on_deck"}
    assert set(schema.TrackInput.model_fields) == names
    docs = (ROOT / "docs" / "input.md").read_text()
    assert [n for n in sorted(names) if f"`{n}`" not in docs] == []


@pytest.mark.parametrize("name", ["ballasted", "ballastless"])
def test_table_without_values_is_the_preset(write_toml, bridge, vehicle, name):
    """[ttbi.track] with only the preset gives the preset's model, and the same crossing to 1e-12."""
    text = TTBI.replace('type = "ballasted"', f'type = "{name}"') + f'\n[ttbi.track]\npreset = "{name}"\n'
    case = load(write_toml(text))
    table, preset = track_model(case.ttbi.track), TRACK_MODELS[name]()
    assert [getattr(table, f) for f in PHYSICAL] == [getattr(preset, f) for f in PHYSICAL]
    a = crossing(bridge, vehicle, 250 / 3.6, [L / 2], approach=20.0, track=preset)
    b = crossing(bridge, vehicle, 250 / 3.6, [L / 2], approach=20.0, track=table)
    for x, y in (
        (a.wheel_forces, b.wheel_forces),
        (a.deck_displacement, b.deck_displacement),
        (a.deck_acceleration, b.deck_acceleration),
    ):
        np.testing.assert_allclose(y, x, rtol=1e-12, atol=1e-12 * np.abs(x).max())


def test_every_default_is_listed_with_its_preset_and_source(write_toml):
    """Each value the user did not give is a recorded default naming the preset and its source."""
    case = _case(write_toml, 'pad_stiffness_per_rail_seat = "100 MN/m"\n')
    track = {s.key: s for s in case.settings if s.key.startswith("ttbi.track.")}
    given = track.pop("ttbi.track.pad_stiffness_per_rail_seat")
    assert given.origin == "input" and given.text == "100 MN/m" and "x 2 for both rails" in given.note
    assert track.pop("ttbi.track.preset").origin == "default"
    assert len(track) == 14 and all(s.origin == "default" and "preset 'ballasted'" in s.note for s in track.values())
    assert (
        "Zhai, Wang & Lin (2004): 137.75e6 N/m per rail seat, doubled" in track["ttbi.track.ballast_stiffness_per_support"].note
    )


@pytest.mark.parametrize(
    "key, value, field, expected",
    [
        ("pad_stiffness_per_rail_seat", "100 MN/m", "k1", 200e6),
        ("pad_stiffness_per_support", "100 MN/m", "k1", 100e6),
        ("rail_bending_stiffness_per_rail", "6.308 MN*m^2", "rail_bending_stiffness", 12.616e6),
        ("rail_mass_per_track", "120 kg/m", "rail_mass", 120.0),
        ("sleeper_mass_per_support", "366 kg", "m2", 366.0),
        ("ballast_mass_per_rail_seat", "1450 kg", "m3", 2900.0),
        ("subballast_damping_per_support", "0 N*s/m", "c3", 0.0),
        ("support_spacing", "0.65 m", "spacing", 0.65),
        ("ballast_on_deck", '"with_deck"', "ballast_moves_with_deck", True),
    ],
)
def test_an_override_changes_its_parameter_only(write_toml, key, value, field, expected):
    """A value given replaces its own field (per rail: doubled), every other stays the preset's."""
    quoted = value if value.startswith('"') else f'"{value}"'
    model = track_model(_case(write_toml, f"{key} = {quoted}\n").ttbi.track)
    preset = TRACK_MODELS["ballasted"]()
    assert getattr(model, field) == pytest.approx(expected, rel=1e-12)
    assert [f for f in PHYSICAL if getattr(model, f) != getattr(preset, f)] == [field]


def test_slab_mass_per_length_follows_the_spacing():
    """The slab mass is given per metre: the mass per support is it times the spacing."""
    model, _, problems = user_track("ballastless", {"slab_mass_per_length": 2304.0, "support_spacing": 0.65})
    assert problems == [] and model.m2 == pytest.approx(2304.0 * 0.65)
    assert user_track("ballastless", {"support_spacing": 0.65})[0].m2 == pytest.approx(2400 * 0.96 * 0.65)


def rail_deflection(model, start: float, end: float, deck_length: float, x: float, Q: float) -> float:
    """The rails' static deflection at x [m] under a wheelset's load Q [N] (half on each rail) on
    the track from start to end [m], a rigid deck of deck_length [m] at 0 (`track3d`)."""
    track = track_3d(model, start, end, deck_length)
    w, theta = static_track_3d(track, np.array([x]), np.array([Q / 2, Q / 2]), np.zeros(2))
    return rail_at(track, w, theta, R_Z_LEFT, x)


def test_user_track_rail_deflection_against_the_winkler_beam():
    """Static rail deflection under Q = 100 kN on a user track (soft pads 40 MN/m per support),
    against the Winkler beam w0 = Q beta / (2 k_f) with k the three layers in series (Hetenyi 1946):
    within the 15 % of the discrete-support test in test_ttbi, and here within 1 % (beta s = 0.58;
    the difference is 0.1 %)."""
    model, _, _ = user_track("ballasted", {"pad_stiffness_per_support": 40e6})
    ours = rail_deflection(model, -30.0, 30.0, 1.0, 0.0, 100e3)
    closed = _winkler_w0(100e3, _series(model.k1, model.k2, model.k3), model.spacing, model.rail_bending_stiffness)
    assert ours == pytest.approx(closed, rel=0.01)


def test_ballast_moving_with_the_deck_leaves_pads_and_ballast_on_the_deck():
    """With ballast_on_deck = 'with_deck' the rail over the (rigid, static) deck rests on pads and
    ballast springs in series only: the Winkler w0 with that k, 1 % as above; with the preset's
    'sprung' ballast the sub-ballast is in series too (Winkler w0 with the three layers, 1 %)."""
    model, _, _ = user_track("ballasted", {"pad_stiffness_per_support": 40e6, "ballast_on_deck": "with_deck"})
    track = mesh(model, -30.0, 90.0, 60.0)
    assert track.rigid_ballast.sum() == track.on_bridge.sum() > 0
    ours = rail_deflection(model, -30.0, 90.0, 60.0, 30.0, 100e3)
    closed = _winkler_w0(100e3, _series(model.k1, model.k2), model.spacing, model.rail_bending_stiffness)
    assert ours == pytest.approx(closed, rel=0.01)
    sprung = rail_deflection(dataclasses.replace(model, ballast_moves_with_deck=False), -30.0, 90.0, 60.0, 30.0, 100e3)
    closed = _winkler_w0(100e3, _series(model.k1, model.k2, model.k3), model.spacing, model.rail_bending_stiffness)
    assert sprung == pytest.approx(closed, rel=0.01)


def test_approach_slab_changes_the_support_over_its_length_only():
    """The approach slab adds its mass per support to the ballast mass and scales the sub-ballast
    over [-L_a, 0) and (L, L + L_a], nowhere else; the rail over a long (36 m) soft approach zone
    deflects as the Winkler beam on the softened layers (1 %)."""
    model, _, problems = user_track(
        "ballasted",
        {"approach_slab_length": 36.0, "approach_slab_mass_per_length": 2000.0, "approach_support_stiffness_ratio": 0.5},
    )
    assert problems == []
    track = mesh(model, -80.0, 105.0, 24.0)
    zone = ((track.x > -36.0 - 1e-9) & (track.x < -1e-9)) | ((track.x > 24.0 + 1e-9) & (track.x < 60.0 + 1e-9))
    assert zone.sum() == 2 * 60
    np.testing.assert_allclose(track.m3[zone], model.m3 + 2000.0 * model.spacing)
    np.testing.assert_allclose(track.k3[zone], 0.5 * model.k3)
    np.testing.assert_allclose(track.m3[~zone], model.m3)
    np.testing.assert_allclose(track.k3[~zone], model.k3)
    for name in ("k1", "c1", "m2", "k2", "c2", "c3"):
        np.testing.assert_allclose(getattr(track, name), getattr(model, name))
    ours = rail_deflection(model, -80.0, 105.0, 24.0, -20.0, 100e3)
    closed = _winkler_w0(100e3, _series(model.k1, model.k2, 0.5 * model.k3), model.spacing, model.rail_bending_stiffness)
    assert ours == pytest.approx(closed, rel=0.01)


def test_approach_slab_acts_on_the_wheels_only_near_it(bridge, vehicle):
    """A soft approach zone (sub-ballast x 0.3 over 5 m at each deck end) leaves the wheel forces
    unchanged (1e-6) while the first wheel is more than 15 m before it, and changes them by more
    than 1 % as the wheels cross it."""
    base = TRACK_MODELS["ballasted"]()
    soft = dataclasses.replace(base, approach_length=5.0, approach_stiffness_ratio=0.3)
    a = crossing(bridge, vehicle, 200 / 3.6, [L / 2], approach=30.0, track=base)
    b = crossing(bridge, vehicle, 200 / 3.6, [L / 2], approach=30.0, track=soft)
    far = a.wheel_position(0) < -20.0
    scale = np.abs(a.wheel_forces).max()
    assert np.abs(b.wheel_forces[:, far] - a.wheel_forces[:, far]).max() < 1e-6 * scale
    assert np.abs(b.wheel_forces - a.wheel_forces).max() > 1e-2 * scale


def test_ballast_moving_with_the_deck_loads_the_deck(bridge):
    """A slow (36 km/h) 200 kN wheel crossing on the track whose ballast moves with the deck: the
    deck's largest midspan deflection is the static Q L^3 / (48 EI) within 1 % (0.1 % here), as on
    the preset (0.05 %)."""
    heavy = sprung_mass_train("one mass", 18_000.0, 2.0e6, 1.0e5, 2387.0, [0.0])
    Q = float(heavy.static_wheel_loads()[0])
    static = Q * L**3 / (48 * EI)
    for model in (TRACK_MODELS["ballasted"](), user_track("ballasted", {"ballast_on_deck": "with_deck"})[0]):
        result = crossing(bridge, heavy, 10.0, [L / 2], approach=20.0, track=model)
        assert result.deck_displacement.max() == pytest.approx(static, rel=0.01)


def test_the_ttb2d_benchmark_track_enters_as_given(write_toml):
    """The track of TTB-2D (D. Cantero, TTB-2D: Train-Track-Bridge interaction simulation tool for
    Matlab, SoftwareX 20 (2022) 101253; file TrackProp_Zhai_et_al_WithBallastOnBridge.m of
    github.com/DanielCanteroNTNU/TTB-2D), entered with its own numbers: its 2D model doubles the rail
    (I x 2, mass x 2) and the sleeper (125.5 x 2 kg) and uses the pad, ballast and sub-ballast values
    once for the whole track; on the bridge its ballast mass is the beam's (B54_ModelMatrices.m: "The
    mass of ballast on bridge is distributed to all the Beam's vertical DOF"). Its 0.1 % rail damping
    has no key here (the rail is undamped)."""
    table = """
preset = "ballasted"
rail_bending_stiffness_per_track = "2.059e11 Pa * 6.434e-5 m^4"
rail_mass_per_track = "121.28 kg/m"
pad_stiffness_per_support = "6.5e7 N/m"
pad_damping_per_support = "7.5e4 N*s/m"
support_spacing = "0.6 m"
sleeper_mass_per_support = "251 kg"
ballast_mass_per_support = "531.4 kg"
ballast_stiffness_per_support = "137.75e6 N/m"
ballast_damping_per_support = "5.88e4 N*s/m"
subballast_stiffness_per_support = "77.5e6 N/m"
subballast_damping_per_support = "3.115e4 N*s/m"
ballast_on_deck = "with_deck"
"""
    case = _case(write_toml, table)
    model = track_model(case.ttbi.track)
    expected = {
        "rail_bending_stiffness": 2.059e11 * 6.434e-5, "rail_mass": 121.28, "k1": 6.5e7, "c1": 7.5e4, "spacing": 0.6, "m2": 251.0,
        "m3": 531.4, "k2": 137.75e6, "c2": 5.88e4, "k3": 77.5e6, "c3": 3.115e4,
    }  # fmt: skip
    assert {k: getattr(model, k) for k in expected} == pytest.approx(expected, rel=1e-12)
    assert model.ballast_moves_with_deck
    assert not any(s.origin == "default" for s in case.settings if s.key.startswith("ttbi.track.") and "approach" not in s.key)


@pytest.mark.parametrize(
    "table, key, expected, found",
    [
        (
            'pad_stiffness_per_support = "1 MN/m"\npad_stiffness_per_rail_seat = "1 MN/m"\n',
            "ttbi.track.pad_stiffness_per_rail_seat",
            "one of pad_stiffness_per_support or",
            "both",
        ),
        (
            'slab_bending_stiffness = "244.8 MN*m^2"\n',
            "ttbi.track.slab_bending_stiffness",
            "a key of the 'ballasted' track",
            "a key of the 'ballastless' track",
        ),
        (
            'ballast_mass_per_support = "2900 kg/m"\n',
            "ttbi.track.ballast_mass_per_support",
            "a mass such as",
            "which is a mass per length",
        ),
        ('pad_stiffness_per_support = "-1 MN/m"\n', "ttbi.track.pad_stiffness_per_support", "a spring stiffness between 1 kN/m and 100 GN/m", "'-1 MN/m'"),
        (
            "approach_support_stiffness_ratio = 2.0\n",
            "ttbi.track.approach_support_stiffness_ratio",
            "approach_slab_length > 0",
            "approach_slab_length = 0 m",
        ),
        ('approach_slab_length = "150 m"\n', "ttbi.track.approach_slab_length", "shorter than ttbi.approach", "150.0 m"),
        ('ballast_on_deck = "glued"\n', "ttbi.track.ballast_on_deck", "'sprung' or 'with_deck'", "'glued'"),
        ('preset = "ballastless"\n', "ttbi.track.preset", "the track type of [track] ('ballasted')", "'ballastless'"),
        (
            'pad_stifness_per_support = "1 MN/m"\n',
            "ttbi.track.pad_stifness_per_support",
            "pad_stiffness_per_support",
            "unknown key",
        ),
    ],
)
def test_track_table_mistakes(write_toml, table, key, expected, found):
    with pytest.raises(InputError) as info:
        _case(write_toml, table)
    problems = info.value.problems
    assert len(problems) == 1, problems
    assert problems[0].key == key and expected in problems[0].expected and found in problems[0].found


def test_track_table_mistake_exits_with_status_2(write_toml):
    path = write_toml(TTBI + '\n[ttbi.track]\npad_stiffness_per_support = "1 MN"\n')
    run = subprocess.run([sys.executable, "-m", "eurocheck", str(path)], check=False, capture_output=True, text=True)
    assert run.returncode == 2
    assert "ttbi.track.pad_stiffness_per_support" in run.stdout + run.stderr
