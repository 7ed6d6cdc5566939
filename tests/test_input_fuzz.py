"""Any value at any key gives a Case or a clear InputError, never another exception (no traceback)."""

import re

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from eurocheck.config.loader import load, load_variants
from eurocheck.errors import InputError
from conftest import MINIMAL

KEYS = re.findall(r"^(\w+) = ", MINIMAL, flags=re.M)
VALUES = st.sampled_from(
    ['"20 m"', '"-1 m"', '"0 m"', '"1e400 m"', '"nan m"', '"5 Hz"', '"abc"', '""', "0", "-3", "1.5", "true", "[]", '["20 m"]', "{}", '{ a = 1 }',
     '"20 m/s"', '"3 %"', '"HSLM-A1"', '[["0 m", "1 kN"]]', '"1 kN"', "1e308"]
)  # fmt: skip


@settings(max_examples=150, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(key=st.sampled_from(KEYS), value=VALUES)
def test_any_value_is_handled(tmp_path_factory, key, value):
    text = re.sub(rf"^{key} = .*$", f"{key} = {value}", MINIMAL, count=1, flags=re.M)
    path = tmp_path_factory.mktemp("fuzz") / "bridge.toml"
    path.write_text(text)
    try:
        case = load(path)
    except InputError as exc:
        assert exc.problems and all(p.file == str(path) and p.expected and p.found for p in exc.problems)
        return
    assert case.span > 0 and case.speed_min <= case.speed_max


@pytest.mark.parametrize("value", ['{ "bridge.span" = "15 kg" }', '{ "bridge" = 3 }', '{ "nope.key" = 1 }', '{ "bridge.span.x" = "1 m" }', "3"])
def test_bad_variants_are_input_errors(write_toml, value):
    path = write_toml(MINIMAL + f'[[variants]]\nname = "v"\nset = {value}\n')
    with pytest.raises(InputError):
        load_variants(path)
