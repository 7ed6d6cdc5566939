"""Benchmark of the assembled 3D crossing (issue 10, performance): the D5.1 25 m slab bridge
(examples/d51-slab-25m-ttbi, built as benchmarks/parallel_study.py does) crossed by the full
HSLM-A3 in 3D (46 wheelsets) at 390 km/h, +-100 m approach, rails rigid on the deck ("track
none"; the issue's ballastless two-rail track: benchmarks/ttbi_3d_track_d51.py).

Cases: smooth track (S1002/60E1 1:40), and one d51-alert-limit per-rail realisation (level,
alignment, cross-level, gauge; rail_irregularity.rail_profiles, seed 1) on S1002/60E1 1:40 and on
the conical 1:40 wheel with a 70 degree flange; the vertical-plane crossing of the same train,
bridge and speed as the baseline. Prints the one-off costs (contact tables, the realisation), the
first call (numba's cache load or compile), then best-of-N wall and process CPU time per crossing.
"""

from __future__ import annotations

import argparse
import time

from common import APPROACH, SPEED, d51_bridge_and_train, timed

from eurocheck.ttbi.errors3d import TTBI3DError
from eurocheck.ttbi.irregularity import PROFILE_CLASSES
from eurocheck.ttbi.model3d import WheelRailSpec, irregularity_grid, setup_3d
from eurocheck.ttbi.outcome3d import crossing_maxima_3d
from eurocheck.ttbi.rail_irregularity import rail_profiles
from eurocheck.ttbi.simulate import crossing

def report(name: str, job, repeat: int) -> None:
    try:
        (result, m), wall, cpu = timed(job, repeat)
    except TTBI3DError as error:
        print(f"{name}: {error}")
        return
    steps = result.time[-1] / result.time_step
    print(f"{name}: best wall {wall:.2f} s, CPU {cpu:.2f} s, dt {result.time_step * 1e6:.1f} us, {wall / steps * 1e6:.1f} us/step; "
          f"Nadal {m.safety.nadal.value:.3f}, unloading {m.safety.unloading.value:.3f}, deck {m.deck_acceleration.max():.2f} m/s2, "
          f"max wheelset offset {m.wheelset_lateral_max.max() * 1e3:.2f} mm, lift-off {m.lift_off}")  # fmt: skip


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--repeat", type=int, default=2)
    args = parser.parse_args()
    case, bridge, train = d51_bridge_and_train()
    (profiles, wall, cpu) = timed(lambda: rail_profiles(PROFILE_CLASSES["d51-alert-limit"], irregularity_grid(bridge, train, APPROACH), seed=1), 1)
    print(f"one alert-limit per-rail realisation ({profiles.x.size} points, 2000 waves x 4 components): wall {wall:.2f} s, CPU {cpu:.2f} s")
    setups = {}
    for label, spec, track in (
        ("smooth, S1002/60E1", WheelRailSpec(), None),
        ("alert limit, S1002/60E1", WheelRailSpec(), profiles),
        ("alert limit, conical 1:40", WheelRailSpec(wheel="conical", rail="60E1"), profiles),
    ):
        setups[label], wall, cpu = timed(lambda: setup_3d(train, bridge, spec, track, case.output_points, APPROACH), 1)
        print(f"setup {label} (contact tables cached per pair): wall {wall:.2f} s, CPU {cpu:.2f} s")
    start = time.perf_counter()
    crossing_maxima_3d(setups["smooth, S1002/60E1"], SPEED)
    print(f"first 3D crossing (numba cache load or compile + one crossing): {time.perf_counter() - start:.1f} s")
    crossing(bridge, train, SPEED, setups["smooth, S1002/60E1"].points, approach=APPROACH)
    _, wall, cpu = timed(lambda: crossing(bridge, train, SPEED, setups["smooth, S1002/60E1"].points, approach=APPROACH), args.repeat)
    print(f"vertical-plane crossing (baseline, same train, bridge, speed, rigid deck line): best wall {wall:.2f} s, CPU {cpu:.2f} s")
    for label, setup in setups.items():
        report(f"3D {label}", lambda: crossing_maxima_3d(setup, SPEED), args.repeat)


if __name__ == "__main__":
    main()
