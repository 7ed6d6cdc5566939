"""examples/slab-15m-ballasted-3d: the per-rail geometry file it runs on.

rails.csv is one realisation of eurocheck's D5.1 alert-limit generator written by the example's
make_rails.py (the example README says so: it is not a measurement). The file is what that script
writes, byte for byte, and eurocheck's reader measures in it the sigma the generator aimed at:
InBridge4EU D5.1 (seed 002), section 3.3, alert limit: sigma in 3-25 m of 1.25 mm level and
0.85 mm alignment. The crossing's own numbers are asserted with every example in test_examples.
"""

import importlib.util

import pytest

from eurocheck.ttbi.rail_irregularity import read_rail_profiles
from conftest import ROOT

FOLDER = ROOT / "examples" / "slab-15m-ballasted-3d"


def _make_rails():
    spec = importlib.util.spec_from_file_location("make_rails", FOLDER / "make_rails.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def test_rails_csv_is_what_make_rails_writes(tmp_path):
    written = tmp_path / "rails.csv"
    _make_rails().write(written)
    assert written.read_bytes() == (FOLDER / "rails.csv").read_bytes()


def test_the_file_measures_d51_alert_limit_sigmas():
    """D5.1 section 3.3 (alert limit): level 1.25 mm and alignment 0.85 mm in 3-25 m, measured by
    the reader on the file as resampled (0.05 m), within 1 %; the file carries all four components."""
    (rails,) = read_rail_profiles(FOLDER / "rails.csv").realisations
    measured = {s.component: s.measured for s in rails.sigmas}
    assert set(measured) == {"level", "alignment", "cross_level", "gauge"}
    assert measured["level"] == pytest.approx(1.25e-3, rel=0.01)
    assert measured["alignment"] == pytest.approx(0.85e-3, rel=0.01)
