import contextlib
import hashlib
import pickle
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent
EXAMPLES = sorted(p.parent for p in (ROOT / "examples").glob("*/bridge.toml"))

#: The tests that share the examples' analyses (sharing_example_analyses) run in one process
#: under pytest-xdist (--dist loadgroup): spread over several, each would compute them again.
SHARES_EXAMPLE_ANALYSES = pytest.mark.xdist_group("example_analyses")

#: analysis.run's results of the examples' cases, by the SHA-256 of the pickled case
_EXAMPLE_ANALYSES: dict[str, object] = {}


@contextlib.contextmanager
def sharing_example_analyses():
    """Within the block, analysis.run (the command line's included) computes the analysis of an
    example's case once per test session and returns that result again for an identical case
    (the same pickled content: a case changed in any way is computed anew); every other case
    runs as always. For the tests that judge the examples' results several ways (the command
    line's JSON and PDF, every shipped rule set, the README's figures): each example's analysis,
    the costly part, is computed once. Not for tests that compare runs (workers, step sizes)."""
    from eurocheck import analysis

    run = analysis.run
    examples = (ROOT / "examples").resolve()

    def shared_run(case, progress=None, workers=None):
        if Path(case.path).resolve().parent.parent != examples:
            return run(case, progress, workers)
        key = hashlib.sha256(pickle.dumps(case)).hexdigest()
        if key not in _EXAMPLE_ANALYSES:
            _EXAMPLE_ANALYSES[key] = run(case, progress, workers)
        elif progress is not None:
            for response in _EXAMPLE_ANALYSES[key].trains:
                progress(response.train.name)
        return _EXAMPLE_ANALYSES[key]

    with pytest.MonkeyPatch.context() as patch:
        patch.setattr(analysis, "run", shared_run)
        yield


@pytest.fixture
def shared_example_analyses():
    """sharing_example_analyses for one test."""
    with sharing_example_analyses():
        yield


@pytest.fixture
def write_toml(tmp_path):
    """Write a bridge.toml from text and return its path."""

    def write(text: str, name: str = "bridge.toml") -> Path:
        path = tmp_path / name
        path.write_text(text, encoding="utf-8")
        return path

    return write


MINIMAL = """
[project]
name = "Test bridge"
[bridge]
type = "simply_supported"
span = "20 m"
mass_per_length = "15 t/m"
natural_frequency = "5 Hz"
material = "prestressed_concrete"
damping = "1 %"
[track]
type = "ballasted"
[line]
max_speed = "250 km/h"
[analysis]
method = "moving_load"
speed_min = "200 km/h"
speed_max = "300 km/h"
speed_step = "10 km/h"
[trains]
use = ["HSLM-A1"]
"""


def ttbi_input(name: str, analysis: str, ttbi: str) -> str:
    """bridge.toml text: a 20 m simple span (15 t/m, 5 Hz, 1 %) on a 200 km/h ballasted line, run
    by TTBI with HSLM-A1 under EN1990-A2 and EN14363; `analysis` and `ttbi` are the speed lines
    and the [ttbi] lines."""
    return f"""
[project]
name = "{name}"
[bridge]
type = "simply_supported"
span = "20 m"
mass_per_length = "15 t/m"
natural_frequency = "5 Hz"
material = "prestressed_concrete"
damping = "1 %"
[track]
type = "ballasted"
[line]
max_speed = "200 km/h"
[analysis]
method = "ttbi"
{analysis}
[trains]
use = ["HSLM-A1"]
[ttbi]
{ttbi}
[rules]
sets = ["EN1990-A2", "EN14363"]
"""

