"""Benchmark: the full HSLM-A1...A10 moving-load sweep of issue #2 (not a test).

Simply supported 20 m bridge, m = 15 t/m, n0 = 5 Hz, damping 1 %, 3 modes, midspan,
120-400 km/h in 5 km/h steps: 10 trains x 57 speeds = 570 train-speed runs. The reference is
an open-source JavaScript moving-load tool doing the same sweep in 0.40 s in-process on this
machine; the goal is at most half of that, after import, with the same maxima.

    python benchmarks/hslm_sweep.py [--repeat N]

Prints the best and median wall time over N repeats (the machine is shared: the best is the
least disturbed) and the peak acceleration and displacement of every train.
"""

from __future__ import annotations

import argparse
import statistics
import time

import numpy as np

from eurocheck.bridges.simply_supported import SimplySupportedBeam, bending_stiffness_from_frequency
from eurocheck.solver.moving_load import sweep
from eurocheck.trains.hslm import HSLM_A_NAMES, hslm_a_train

L, m, n0, zeta = 20.0, 15e3, 5.0, 0.01


def run_sweep():
    beam = SimplySupportedBeam(L, m, bending_stiffness_from_frequency(n0, L, m), np.arange(1, 4), np.full(3, zeta))
    speeds = np.arange(120.0, 400.0 + 1e-9, 5.0) / 3.6
    trains = [hslm_a_train(name) for name in HSLM_A_NAMES]
    return speeds, [sweep(beam, train, speeds, np.array([L / 2])) for train in trains]


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeat", type=int, default=15)
    args = parser.parse_args()
    run_sweep()  # warm-up: first-call allocations and imports inside numpy/scipy
    times = []
    for _ in range(args.repeat):
        start = time.perf_counter()
        speeds, results = run_sweep()
        times.append(time.perf_counter() - start)
    runs = sum(r.speeds.size for r in results)
    print(f"HSLM-A sweep: {len(results)} trains x {speeds.size} speeds = {runs} runs")
    print(f"wall time: best {min(times):.3f} s, median {statistics.median(times):.3f} s over {args.repeat} repeats (goal <= 0.20 s)")
    print(f"{'train':>9} {'a_max [m/s2]':>13} {'at [km/h]':>10} {'w_max [mm]':>11} {'at [km/h]':>10}")
    for r in results:
        ia, iw = int(np.argmax(r.acceleration_max[:, 0])), int(np.argmax(r.displacement_max[:, 0]))
        print(f"{r.train:>9} {r.acceleration_max[ia, 0]:13.4f} {speeds[ia] * 3.6:10.0f} {1e3 * r.displacement_max[iw, 0]:11.4f} {speeds[iw] * 3.6:10.0f}")


if __name__ == "__main__":
    main()
