"""Irregularities per rail (level, alignment, cross-level, gauge): the spectra at spot values, the
generation to D5.1's target sigmas in the EN 13848 D1 band, the PSD of long realisations, the
per-rail sign conventions, the seed, measured CSV profiles and the level the TTBI runs on."""

import dataclasses

import numpy as np
import pytest
import scipy.signal

from eurocheck.errors import InputError
from eurocheck.ttbi import irregularity as irr
from eurocheck.ttbi import rail_irregularity as rails
from eurocheck.ttbi.sweep import profiles

CLASSES = irr.PROFILE_CLASSES
X_TRACK = np.arange(-60.0, 190.0, 0.05)  # 250 m: an approach, a deck and part of a train [m]


@pytest.mark.parametrize(
    "function, args, expected",
    [
        (irr.S_german, (4.032e-7,), 1.17724e-6),  # 4.032e-7 x 0.679965 / (0.250424 x 0.929965)
        (irr.S_german_alignment, (2.119e-7,), 6.18692e-7),  # the same form with A_a
        (irr.S_german_cross_level, (4.032e-7, 0.75), 1.18417e-6),  # x Omega^2 / (b^2 (Omega^2 + 0.438^2))
        (irr.S_german_gauge, (0.532e-7,), 8.78873e-8),  # x Omega^2 / (Omega^2 + 0.438^2)
    ],
)
def test_german_spectra_at_a_spot_value(function, args, expected):
    """The German spectra at Omega = 0.5 rad/m, low interference, against the formulas worked by hand:
    S_v, S_a from shared/domain/standards.md (Omega_c = 0.8246, Omega_r = 0.0206 rad/m); S_c (cross-level
    angle, b = 0.75 m) and S_g (gauge, A_g [verify]) in the form of the secondary sources cited on
    irregularity.S_german_cross_level / S_german_gauge (Omega_s = 0.4380 rad/m)."""
    assert function(np.array([0.5]), *args)[0] == pytest.approx(expected, rel=1e-5)


@pytest.mark.parametrize(
    "name, level, alignment",
    [("d51-alert-limit", 1.25e-3, 0.85e-3), ("d51-high-quality", 0.40e-3, 0.30e-3), ("d51-alert-x1.5", 1.875e-3, 1.275e-3), ("d51-alert-x2", 2.50e-3, 1.70e-3)],
)
def test_level_and_alignment_meet_the_d51_target_in_d1(name, level, alignment):
    """InBridge4EU D5.1 (seed 002), section 3.3: sigma_3-25 1.25 mm level / 0.85 mm alignment at the
    alert limit, 0.40 / 0.30 mm high quality; section 5.2.1: the alert limit x 1.5 and x 2. Every
    realisation measures its target in D1 (the same Butterworth measure) to 1e-9 relative: the
    generator scales each realisation by target / measured."""
    x = X_TRACK
    found = rails.rail_profile_set(CLASSES[name], x, seed=1, realisations=2)
    for realisation in found.realisations:
        by_name = {s.component: s for s in realisation.sigmas}
        assert by_name["level"].target == pytest.approx(level, rel=1e-12)
        assert by_name["alignment"].target == pytest.approx(alignment, rel=1e-12)
        for s in (by_name["level"], by_name["alignment"]):
            assert s.measured == pytest.approx(s.target, rel=1e-9), s.component
            assert s.measured == pytest.approx(irr.band_sigma(x, realisation.component(s.component)), rel=1e-12)
        assert by_name["cross_level"].target_source == by_name["gauge"].target_source == "PSD integral x scale"
    assert len(found.sigma_rows()) == 2 * 4
    assert {row[0] for row in found.sigma_rows()} == {1, 2}


def test_cross_level_and_gauge_carry_the_psd_sigma_times_the_scale():
    """Cross-level and gauge have no D5.1 target: their amplitudes are the PSD's times the class's
    scale, so the x 2 class's cross-level is exactly twice the alert limit's for the same seed."""
    base = rails.rail_profiles(CLASSES["d51-alert-limit"], X_TRACK, seed=4)
    doubled = rails.rail_profiles(CLASSES["d51-alert-x2"], X_TRACK, seed=4)
    np.testing.assert_allclose(doubled.cross_level, 2 * base.cross_level, rtol=1e-12, atol=1e-15)
    np.testing.assert_allclose(doubled.gauge, 2 * base.gauge, rtol=1e-12, atol=1e-15)
    np.testing.assert_allclose(doubled.level, 2 * base.level, rtol=1e-9, atol=1e-15)  # both scaled to their targets
    target = {s.component: s.target for s in doubled.sigmas}
    assert target["cross_level"] == pytest.approx(2 * rails.component_sigma_expected(CLASSES["d51-alert-limit"], "cross_level"))


@pytest.fixture(scope="module")
def long_set():
    """6 km of the German low-interference class at 0.1 m (unscaled: no target), seed 11."""
    cls = CLASSES["german-low"]
    return cls, rails.rail_profiles(cls, np.arange(0.0, 6000.0, 0.1), seed=11)


@pytest.mark.parametrize("component", rails.COMPONENTS)
def test_long_realisation_follows_its_spectrum(component, long_set):
    """A 6 km realisation of the German low-interference class (unscaled: no target): its Welch PSD
    (scipy.signal.welch, 8192-point Hann segments, 50 % overlap: 13 segments, relative standard
    error of one bin about 1/sqrt(13) = 0.28) averaged over the 155 bins of 5-100 m wavelengths
    (neighbours correlated by the window: about 77 independent) is within 10 % of the component's
    spectrum: about three standard errors of the mean (0.03), which also covers the window's leakage
    on the steep spectrum near the band ends."""
    cls, found = long_set
    r = found.component(component)
    f, Pxx = scipy.signal.welch(r, fs=10.0, nperseg=8192)  # one-sided, per cycle/m
    Omega = 2 * np.pi * f
    band = (Omega > 2 * np.pi / 100) & (Omega < 2 * np.pi / 5)
    ratio = (Pxx[band] / (2 * np.pi)) / rails.component_spectra(cls, Omega[band])[component]
    assert np.mean(ratio) == pytest.approx(1.0, abs=0.10)
    sigma = {s.component: s for s in found.sigmas}[component]
    assert sigma.target == pytest.approx(rails.component_sigma_expected(cls, component), rel=1e-12)
    # the Butterworth D1 measure of a 6 km record: within 15 % of the PSD integral (it reads about 7 % low)
    assert sigma.measured == pytest.approx(sigma.target, rel=0.15)


def test_per_rail_profiles_follow_the_documented_signs():
    """z_L = w - c/2, z_R = w + c/2, y_L = a - g/2, y_R = a + g/2 (rail_irregularity's docstring):
    the level is the mean of the rails, the cross-level the right rail's dip minus the left's
    (positive: the left rail higher), the gauge the right rail's lateral position minus the left's."""
    set_ = rails.rail_profiles(CLASSES["d51-alert-limit"], X_TRACK, seed=2)
    w = set_.level
    c, g = set_.cross_level, set_.gauge
    np.testing.assert_allclose(set_.z_left, w - c / 2, atol=1e-15)
    np.testing.assert_allclose(set_.z_right, w + c / 2, atol=1e-15)
    np.testing.assert_allclose(set_.y_right - set_.y_left, g, atol=1e-15)
    # the identities above hold by algebra; this does not: the level is level_profile's, to round-off of (z_L + z_R) / 2
    np.testing.assert_allclose(w, irr.level_profile(CLASSES["d51-alert-limit"], X_TRACK, 2), rtol=0, atol=1e-17)
    assert np.std(c) > 0.1 * np.std(w) and np.std(g) > 0.0  # the components are not empty
    z_l, z_r, y_l, y_r = rails.rails_from_components(np.array([1.0]), np.array([0.0]), np.array([0.2]), np.array([0.4]))
    assert (z_l[0], z_r[0], y_l[0], y_r[0]) == pytest.approx((0.9, 1.1, -0.2, 0.2))


def test_reproducible_with_the_seed():
    """The same seed gives the same four profiles bit for bit; another seed gives other ones."""
    cls = CLASSES["d51-alert-limit"]
    first, again, other = (rails.rail_profiles(cls, X_TRACK, seed=s) for s in (5, 5, 6))
    for name in ("z_left", "z_right", "y_left", "y_right"):
        assert np.array_equal(getattr(first, name), getattr(again, name))
        assert not np.allclose(getattr(first, name), getattr(other, name))


def test_the_ttbi_runs_on_the_level_of_the_rail_set():
    """The vertical-plane sweep's profile for realisation k is the level (z_L + z_R) / 2 of the rail
    set with seed + k, and its measured D1 sigma is D5.1's 1.25 mm (seed 002, section 3.3)."""
    cls = CLASSES["d51-alert-limit"]
    x = np.arange(X_TRACK[0], X_TRACK[-1], 0.05)
    runs, sigmas, target = profiles("d51-alert-limit", 2, 7, float(x[0]), float(x[-1]) - 0.05)
    assert target == pytest.approx(1.25e-3)
    assert sigmas == pytest.approx([1.25e-3, 1.25e-3], rel=1e-9)
    for k, run in enumerate(runs):
        level = rails.rail_profiles(cls, run.x0 + run.dx * np.arange(run.r.size), seed=7 + k).level
        far = slice(int(30.0 / run.dx), None)  # past the fade-in
        np.testing.assert_allclose(run.r[far], level[far], rtol=1e-9, atol=1e-12)


def test_a_class_without_a_target_keeps_the_psd_amplitudes():
    """german-high has no EN 13848 target: the sweep's profile is the PSD realisation itself."""
    cls = CLASSES["german-high"]
    np.testing.assert_array_equal(irr.level_profile(cls, X_TRACK, 3), irr.realisation(cls, X_TRACK, 3))
    assert irr.level_sigma_target(cls) == irr.band_sigma_expected(cls)


def test_short_record_and_fra_class_are_refused():
    with pytest.raises(ValueError, match="too short"):
        irr.scaled_to_sigma(np.arange(0.0, 50.0, 0.05), np.ones(1000), 1e-3)
    with pytest.raises(ValueError, match="no alignment or gauge spectrum"):
        rails.rail_profiles(CLASSES["fra-6"], X_TRACK, seed=1)


def test_measured_rail_profiles_from_csv(tmp_path):
    """A measured per-rail CSV (units in the header, mm here) is converted to SI and resampled; the
    components follow the signs above and each carries its measured D1 sigma with no target."""
    x = np.arange(0.0, 200.0, 0.25)
    z_left, z_right = 1.0 * np.sin(2 * np.pi * x / 10.0), 1.0 * np.sin(2 * np.pi * x / 10.0 + 0.5)
    y_left, y_right = 0.5 * np.cos(2 * np.pi * x / 12.0), np.zeros_like(x)
    rows = "\n".join(f"{a},{b},{c},{d},{e}" for a, b, c, d, e in zip(x, z_left, z_right, y_left, y_right))
    path = tmp_path / "rails.csv"
    path.write_text("# measured, invented for the test\nx [m],z_left [mm],z_right [mm],y_left [mm],y_right [mm]\n" + rows + "\n")
    found = rails.read_rail_profiles(path).realisations[0]
    on_grid = np.interp(found.x, x, z_left) * 1e-3
    np.testing.assert_allclose(found.z_left, on_grid, atol=1e-12)
    np.testing.assert_allclose(found.gauge, -np.interp(found.x, x, y_left) * 1e-3, atol=1e-12)
    sigma = {s.component: s for s in found.sigmas}
    assert set(sigma) == set(rails.COMPONENTS) and all(s.target is None for s in sigma.values())
    # the level of two 10 m sines 0.5 rad apart: amplitude cos(0.25) mm, sigma cos(0.25) / sqrt(2) mm
    assert sigma["level"].measured == pytest.approx(np.cos(0.25) / np.sqrt(2) * 1e-3, rel=0.03)
    path.write_text("x [m],z_left [mm],z_right [mm],y_left [mm]\n0,0,0,0\n1,0,0,0\n")
    with pytest.raises(InputError, match="y_left and y_right together"):
        rails.read_rail_profiles(path)


def test_profile_file_per_rail_runs_the_ttbi_on_the_mean_of_the_rails(write_toml, tmp_path):
    """[ttbi] profile_file with z_left and z_right instead of r: the vertical-plane TTBI takes the
    level, their mean (rail_irregularity's signs); neither r nor both rails is refused."""
    from conftest import MINIMAL
    from eurocheck.config.loader import load

    (tmp_path / "profile.csv").write_text("x [m],z_left [mm],z_right [mm]\n0,0,2\n10,1,3\n")
    text = MINIMAL.replace('method = "moving_load"', 'method = "ttbi"') + '[ttbi]\nirregularity = "file"\nprofile_file = "profile.csv"\n'
    x, r = load(write_toml(text)).measured_profile
    assert list(x) == [0.0, 10.0] and list(r) == pytest.approx([1e-3, 2e-3])
    (tmp_path / "profile.csv").write_text("x [m],z_left [mm]\n0,0\n10,1\n")
    with pytest.raises(InputError, match="'z_left \\[m\\]' and 'z_right \\[m\\]'"):
        load(write_toml(text))


def test_a_measured_level_file_is_placed_and_tapered_as_the_3d_rails_are(write_toml, tmp_path):
    """The vertical-plane model's measured profile (ttbi.profile_file, irregularity = "file"),
    placed by irregularity.placed_measured, the function the 3D model's rails go through
    (model3d._on_grid): a file of 1 mm from 0 to 40 m lies on the route at its x, zero outside, each end tapered to zero
    over a quarter of its length (10 m, smoothstep 3 t^2 - 2 t^3: 0.5 mm 5 m inside either end;
    it stepped from 0 to 1 mm under the wheels before); a 40 m file has no sigma in 3-25 m (under
    75 m), a 200 m sine of wavelength 10 m the sine's, sqrt(1/2) of its amplitude within 3 %
    (sigma over the file, not over the route's zeros), both stated in the input record; a file of
    one row is refused (exit 2), as the 3D model's reader refuses it."""
    from conftest import MINIMAL
    from eurocheck.config.loader import load

    measured = (np.array([0.0, 40.0]), np.array([1e-3, 1e-3]))
    (run,), sigmas, target = profiles("file", 1, 1, -100.0, 200.0, measured)
    at = lambda x: float(np.interp(x, run.x0 + run.dx * np.arange(run.r.size), run.r))  # noqa: E731
    assert [at(x) for x in (-1.0, 0.0, 5.0, 10.0, 20.0, 30.0, 35.0, 40.0, 41.0)] == pytest.approx([0, 0, 0.5e-3, 1e-3, 1e-3, 1e-3, 0.5e-3, 0, 0], abs=1e-15)
    assert sigmas == [] and target is None
    text = MINIMAL.replace('method = "moving_load"', 'method = "ttbi"') + '[ttbi]\nirregularity = "file"\nprofile_file = "profile.csv"\n'
    (tmp_path / "profile.csv").write_text("x [m],r [mm]\n0,1\n40,1\n")
    record = next(s for s in load(write_toml(text)).settings if s.key == "ttbi.profile_file")
    assert "tapered to zero over 10 m" in record.note and "over the file: not measured (the file is under 75 m)" in record.note
    x = np.arange(0.0, 200.0001, 0.05)
    (tmp_path / "profile.csv").write_text("x [m],r [mm]\n" + "\n".join(f"{float(v)!r},{float(np.sin(2 * np.pi * v / 10.0))!r}" for v in x) + "\n")
    case = load(write_toml(text))
    _, sigmas, _ = profiles("file", 1, 1, -100.0, 500.0, case.measured_profile)
    assert sigmas == [pytest.approx(np.sqrt(0.5) * 1e-3, rel=0.03)]
    record = next(s for s in case.settings if s.key == "ttbi.profile_file")
    assert f"over the file: level {1e3 * sigmas[0]:.2f} mm" in record.note and "tapered to zero over 20 m" in record.note
    (tmp_path / "profile.csv").write_text("x [m],r [mm]\n5,1\n")  # one row: no length to taper over
    with pytest.raises(InputError, match="at least two rows"):
        load(write_toml(text))


def _one_car_3d(irregularity: str) -> str:
    """bridge.toml text: MINIMAL's 20 m span crossed at 160 km/h in 3D by one car of
    tests/test_vehicles_3d.py, 20 m approaches, with the given [ttbi] irregularity lines."""
    from conftest import MINIMAL
    from test_vehicles_3d import CAR_3D_TOML, CAR_TOML

    text = MINIMAL.replace('method = "moving_load"', 'method = "ttbi"').replace('speed_min = "200 km/h"\nspeed_max = "300 km/h"', 'speed_min = "160 km/h"\nspeed_max = "160 km/h"')
    return text.replace('use = ["HSLM-A1"]', "use = []") + f'[ttbi]\nmodel = "3d"\napproach = "20 m"\n{irregularity}' + CAR_TOML + CAR_3D_TOML


def test_a_measured_rail_file_runs_the_3d_crossing_of_the_profiles_it_holds(write_toml, tmp_path, monkeypatch):
    """ttbi.profile_file with model = "3d": a per-rail CSV (mm) holding 0-40 m of seed 4 of the D5.1
    alert-limit class (a realisation on the crossing's grid, from 20 m before the deck) is placed by
    its x, zero outside its range and tapered to zero over a quarter of its length at each end
    (smoothstep): the crossing equals, every maximum to 1e-9, that of the same class's run given
    those rails (built here from the realisation). The run records the file; its 40 m are too short
    for a sigma in 3-25 m (it was a NaN the loader refused), which the record says and the JSON and
    the model note leave out; no note speaks of realisations or seeds."""
    from types import SimpleNamespace

    from eurocheck import analysis
    from eurocheck.config.loader import load
    from eurocheck.ttbi.model3d import irregularity_grid
    from eurocheck.ttbi.outputs import _model_3d_note

    generated_case = load(write_toml(_one_car_3d('irregularity = "d51-alert-limit"\nrealisations = 1\nseed = 4\n'), "generated.toml"))
    x = irregularity_grid(SimpleNamespace(deck_length=20.0), generated_case.vehicles[0], 20.0)  # the grid reads the deck's length alone
    held = rails.rail_profiles(irr.PROFILE_CLASSES["d51-alert-limit"], x, 4)
    columns = (held.z_left, held.z_right, held.y_left, held.y_right)
    kept = (x > -0.025) & (x < 40.025)  # 0 to 40 m
    rows = "\n".join(",".join(repr(float(v)) for v in (x[i], *(1e3 * c[i] for c in columns))) for i in np.flatnonzero(kept))
    (tmp_path / "rails.csv").write_text("x [m],z_left [mm],z_right [mm],y_left [mm],y_right [mm]\n" + rows + "\n")
    ramp = np.clip(np.minimum(x, 40.0 - x) / 10.0, 0.0, 1.0)
    taper = np.where(kept, 3 * ramp**2 - 2 * ramp**3, 0.0)
    expected = dataclasses.replace(held, **{name: taper * c for name, c in zip(("z_left", "z_right", "y_left", "y_right"), columns)})
    with monkeypatch.context() as patch:
        patch.setattr(rails, "rail_profile_set", lambda *args: rails.RailProfileSet("expected", (expected,)))
        generated = analysis.run(generated_case, workers=1)
    measured_case = load(write_toml(_one_car_3d('irregularity = "file"\nprofile_file = "rails.csv"\n'), "measured.toml"))
    measured = analysis.run(measured_case, workers=1)
    a, b = generated.trains[0].ttbi, measured.trains[0].ttbi
    for name in ("wheel_unloading", "carbody_acceleration", "min_wheel_force"):
        assert getattr(b, name) == pytest.approx(getattr(a, name), rel=1e-9, abs=0), name
    assert set(b.running_safety.values) == set(a.running_safety.values) and "nadal" in a.running_safety.values
    for name, values in a.running_safety.values.items():  # (the instability rms is NaN: one car is shorter than its window)
        np.testing.assert_allclose(b.running_safety.values[name], values, rtol=1e-9, atol=0, err_msg=name)
    assert np.isfinite(a.running_safety.values["nadal"]).all() and np.isfinite(a.running_safety.values["guiding_force_sum"]).all()
    assert measured.trains[0].sweep.acceleration_max == pytest.approx(generated.trains[0].sweep.acceleration_max, rel=1e-9, abs=0)
    assert b.wheel_unloading.max() > 1.001 * rails_smooth_unloading(measured_case)  # the file's profile is felt
    assert (tmp_path / "rails.csv").resolve() in measured_case.input_files and b.profile_sigma_d1 == ()
    record = next(s for s in measured_case.settings if s.key == "ttbi.profile_file")
    assert "measured profiles per rail, vertical and lateral" in record.note and "tapered to zero over 10 m" in record.note
    assert "sigma in 3-25 m over the file: not measured (the file is under 75 m)" in record.note
    assert not any("realisation" in n or "seed" in n for n in measured.notes if n.startswith("TTBI: track model"))
    assert "per-rail irregularities" not in _model_3d_note(measured_case, measured.trains)  # no sigma to list


def rails_smooth_unloading(case) -> float:
    """The largest unloading of `case` on smooth rails [-]."""
    import dataclasses as dc

    from eurocheck import analysis

    smooth = dc.replace(case, ttbi=case.ttbi.model_copy(update={"irregularity": "none", "profile_file": None}), measured_rails=None)
    return float(analysis.run(smooth, workers=1).trains[0].ttbi.wheel_unloading.max())


def test_a_measured_rail_file_with_one_lateral_rail_is_refused_in_3d(write_toml, tmp_path):
    """A per-rail CSV with y_left but no y_right: exit 2 through the command line, naming the file
    and ttbi.profile_file (one rail's alignment gives neither alignment nor gauge)."""
    import subprocess
    import sys

    (tmp_path / "rails.csv").write_text("x [m],z_left [mm],z_right [mm],y_left [mm]\n0,0,2,0\n10,1,3,1\n")
    path = write_toml(_one_car_3d('irregularity = "file"\nprofile_file = "rails.csv"\n'))
    run = subprocess.run([sys.executable, "-m", "eurocheck", str(path), "--no-pdf"], capture_output=True, text=True)
    message = " ".join(run.stderr.split())
    assert run.returncode == 2 and "Traceback" not in run.stderr
    assert "rails.csv" in message and "ttbi.profile_file" in message and "y_left and y_right together" in message


def test_the_blocked_cosine_sum_is_the_direct_sum():
    """irregularity.cosine_sum (blocks of 256 points, 64 blocks at a time) against the direct sum of
    cosines, term by term (D5.1, seed 002, eq. 3), on 20 001 points (two groups and a partial last
    block) of 500 waves: within 1e-13 of the largest value; a prefix of the grid gives the same bits;
    a non-uniform, descending or NaN grid is refused."""
    cls = irr.PROFILE_CLASSES["d51-alert-limit"]
    Omega, dOmega = irr.wave_grid(cls.band, 500)
    S, phase = irr.psd(cls, Omega), irr.random_phases(np.random.default_rng(5), 500)
    x = np.arange(-100.0, 900.05, 0.05)
    assert x.size == 20001
    blocked = irr.cosine_sum(x, Omega, S, dOmega, phase)
    direct = np.array([np.sum(np.sqrt(2.0 * S * dOmega) * np.cos(Omega * xi + phase)) for xi in x])
    assert np.abs(blocked - direct).max() < 1e-13 * np.abs(direct).max()
    assert np.array_equal(irr.cosine_sum(x[:300], Omega, S, dOmega, phase), blocked[:300])
    for bad in (np.array([0.0, 0.1, 0.25]), x[::-1], np.array([0.0, 0.1, np.nan])):
        with pytest.raises(ValueError, match="uniform, increasing grid"):
            irr.cosine_sum(bad, Omega, S, dOmega, phase)
