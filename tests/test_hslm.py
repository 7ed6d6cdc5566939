"""HSLM-A axle lists against EN 1991-2:2003 Annex E (values quoted in shared/domain/standards.md)."""

import numpy as np
import pytest

from eurocheck.trains.hslm import HSLM_A_NAMES, HSLM_A_TABLE, hslm_a_train

# Total length first to last axle [m]: EN 1991-2:2003, Annex E, Table E.1 (standards.md, HSLM-A table).
PUBLISHED_LENGTH = {
    "HSLM-A1": 397.525, "HSLM-A2": 398.525, "HSLM-A3": 397.525, "HSLM-A4": 394.525, "HSLM-A5": 389.525,
    "HSLM-A6": 382.525, "HSLM-A7": 397.525, "HSLM-A8": 387.525, "HSLM-A9": 375.525, "HSLM-A10": 388.525,
}  # fmt: skip


@pytest.mark.parametrize("name", HSLM_A_NAMES)
def test_axle_count_and_length(name):
    """2N + 14 axles and the total length of EN 1991-2 Annex E, Table E.1."""
    N, D, d, P = HSLM_A_TABLE[name]
    train = hslm_a_train(name)
    assert train.axle_count == 2 * N + 14
    assert train.length == pytest.approx(PUBLISHED_LENGTH[name], abs=1e-9)
    assert np.all(train.loads == P * 1e3)


@pytest.mark.parametrize("name", HSLM_A_NAMES)
def test_axle_pattern(name):
    """Power car 0, 3, 14, 17 m; end coach bogie at 20.525 m; articulated bogies every D; symmetric.

    EN 1991-2:2003, Annex E, Figure E.1 (geometry as in standards.md).
    """
    N, D, d, _ = HSLM_A_TABLE[name]
    x = hslm_a_train(name).offsets
    assert x[:6] == pytest.approx([0.0, 3.0, 14.0, 17.0, 20.525, 20.525 + d])
    assert (x[-1] - x[::-1]) == pytest.approx(x)  # the tail mirrors the head
    assert np.all(np.diff(x) > 0)
    centres = (x[6:-6:2] + x[7:-6:2]) / 2
    assert np.diff(centres) == pytest.approx(np.full(N, D))
    assert (x[7:-6:2] - x[6:-6:2]) == pytest.approx(np.full(N + 1, d))
