"""Benchmark of the 3D crossing on the two-rail ballastless track (issue 10, performance): the D5.1
25 m slab bridge (examples/d51-slab-25m-ttbi) crossed by the full HSLM-A3 in 3D (46 wheelsets) at
390 km/h, +-100 m approach, the D5.1 slab track with each rail on its own vertical and lateral
fasteners (eurocheck/ttbi/track3d.py), S1002/60E1 1:40, smooth and with one d51-alert-limit
per-rail realisation (level, alignment, cross-level, gauge; seed 1). The issue's goal: under 20 s
on one core after compilation.

Prints the first call's compilation (numba cache misses, from eurocheck.kernels; with --cold the
kernels compile into an empty NUMBA_CACHE_DIR, else they load from the cache), then best-of-N
wall and process CPU time per crossing for the track, the rails rigid on the deck (the same
realisation), the ballasted two-rail track (the 'ballasted' preset, Zhai, Wang & Lin 2004, with
its lateral values; not D5.1's track: for the cost of its nine rows per node against the slab's
five) and the vertical-plane model on the same ballastless track. At 390 km/h the catalogue
HSLM-A3 hunts over the alert-limit track (its linear critical speed is about 205-275 km/h): such a
crossing is timed to its end and reported as not completed.
"""

from __future__ import annotations

import argparse
import os
import sys
import tempfile
import time

if "--cold" in sys.argv:  # before numba is imported: every kernel compiles
    os.environ["NUMBA_CACHE_DIR"] = tempfile.mkdtemp(prefix="eurocheck-numba-")

from common import APPROACH, SPEED, d51_bridge_and_train, timed  # noqa: E402
from eurocheck.kernels import announced_compilation  # noqa: E402
from eurocheck.ttbi.crossing3d import crossing3d  # noqa: E402
from eurocheck.ttbi.errors3d import TTBI3DError  # noqa: E402
from eurocheck.ttbi.irregularity import PROFILE_CLASSES  # noqa: E402
from eurocheck.ttbi.model3d import WheelRailSpec, irregularity_grid, setup_3d  # noqa: E402
from eurocheck.ttbi.rail_irregularity import rail_profiles  # noqa: E402
from eurocheck.ttbi.simulate import crossing  # noqa: E402
from eurocheck.ttbi.track import ballasted_zhai, ballastless_d51  # noqa: E402

def run(setup):
    """One crossing: its result, or the reason it did not complete (timed either way)."""
    s = setup
    try:
        return crossing3d(s.bridge, s.vehicle, s.contact, SPEED, s.points, s.irregularities, approach=s.approach, track=s.track)
    except TTBI3DError as error:
        return error


def report(label: str, out, wall: float, cpu: float) -> None:
    if isinstance(out, Exception):
        print(f"{label}: best wall {wall:.2f} s, CPU {cpu:.2f} s; not completed: {out}")
        return
    steps = out.time[-1] / out.time_step
    print(f"{label}: best wall {wall:.2f} s, CPU {cpu:.2f} s, dt {out.time_step * 1e6:.1f} us, {cpu / steps * 1e6:.1f} us/step (CPU); "
          f"Q max {out.Q.max() / 1e3:.1f} kN, |Y| max {abs(out.Y).max() / 1e3:.2f} kN, deck {abs(out.deck_vertical_acceleration).max():.2f} m/s2")  # fmt: skip


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--repeat", type=int, default=2)
    parser.add_argument("--cold", action="store_true", help="compile every kernel into an empty numba cache (the first compile time)")
    args = parser.parse_args()
    case, bridge, train = d51_bridge_and_train()
    track = ballastless_d51()
    profiles = rail_profiles(PROFILE_CLASSES["d51-alert-limit"], irregularity_grid(bridge, train, APPROACH), seed=1)
    setups = {
        "track ballastless, smooth": setup_3d(train, bridge, WheelRailSpec(), None, case.output_points, APPROACH, track=track),
        "track ballastless, alert limit": setup_3d(train, bridge, WheelRailSpec(), profiles, case.output_points, APPROACH, track=track),
        "rails rigid on the deck, alert limit": setup_3d(train, bridge, WheelRailSpec(), profiles, case.output_points, APPROACH),
        "track ballasted, smooth": setup_3d(train, bridge, WheelRailSpec(), None, case.output_points, APPROACH, track=ballasted_zhai()),
        "track ballasted, alert limit": setup_3d(train, bridge, WheelRailSpec(), profiles, case.output_points, APPROACH, track=ballasted_zhai()),
    }
    first = setups["track ballastless, smooth"]
    start, cpu = time.perf_counter(), time.process_time()
    with announced_compilation(lambda text: print(text)) as watch:
        run(first)
    print(f"first 3D crossing on the track: wall {time.perf_counter() - start:.1f} s, CPU {time.process_time() - cpu:.1f} s, "
          f"of which compilation wall {watch.seconds:.1f} s, CPU {watch.cpu_seconds:.1f} s")
    for c in watch.compilations:
        if c.depth == 0:
            print(f"  compiled {c.kernel}: wall {c.seconds:.1f} s, CPU {c.cpu_seconds:.1f} s")
    crossing(bridge, train, SPEED, first.points, approach=APPROACH, track=track)
    _, wall, cpu = timed(lambda: crossing(bridge, train, SPEED, first.points, approach=APPROACH, track=track), args.repeat)
    print(f"vertical-plane crossing on the ballastless track (baseline, smooth): best wall {wall:.2f} s, CPU {cpu:.2f} s")
    rigid = setups["rails rigid on the deck, alert limit"]
    crossing3d(rigid.bridge, rigid.vehicle, rigid.contact, SPEED, rigid.points, approach=APPROACH, duration=0.01)  # the rigid-rail kernel's cache load
    for label, setup in setups.items():
        out, wall, cpu = timed(lambda: run(setup), args.repeat)
        report(f"3D {label}", out, wall, cpu)


if __name__ == "__main__":
    main()
