"""The modal moving-load kernels' small loops against the numpy functions they replace."""

import numpy as np

from eurocheck.solver import _modal_kernels as kernels


def test_first_events_is_searchsorted_of_the_sample_numbers():
    """_first_events(sample, N) == np.searchsorted(sample, np.arange(N)) (side 'left'): ties,
    gaps, events past the grid and no event at all."""
    rng = np.random.default_rng(7)
    cases = [np.sort(rng.integers(0, 40, size=60)), np.array([0, 0, 0, 5, 5, 9, 30]), np.array([3, 50, 50]), np.zeros(0, dtype=np.int64)]
    for sample in cases:
        sample = sample.astype(np.int64)
        for n_first in (1, 12, 45):
            np.testing.assert_array_equal(kernels._first_events(sample, n_first), np.searchsorted(sample, np.arange(n_first)))


def test_largest_and_split_are_the_array_expressions():
    """_largest == max and _split(d, v, dt) == the whole samples and remainders of d / v, bit for bit."""
    for values in ([0.0, 2.5, 411.25, 17.3, 3.1], [411.25, 2.5, 411.25], [-3.0], [5.0, -1.0, 4.0]):
        assert kernels._largest(np.array(values)) == max(values)
    distances = np.array([0.0, 2.5, 17.3, 3.1, 411.25])
    speed, dt = 83.3, 0.0031
    whole, rest = kernels._split(distances, speed, dt)
    times = distances / speed
    np.testing.assert_array_equal(whole, np.floor(times / dt).astype(np.int64))
    np.testing.assert_array_equal(rest, times - np.floor(times / dt) * dt)
