"""Write rails.csv: a per-rail track geometry file in the format a measuring car's export is read
in (`ttbi.irregularity = "file"`), here NOT measured: one realisation of eurocheck's own D5.1
alert-limit generator (eurocheck.ttbi.rail_irregularity.rail_profiles, class "d51-alert-limit":
InBridge4EU D5.1 section 3.3, sigma(3-25 m) 1.25 mm level and 0.85 mm alignment, with cross-level
and gauge), seed 2026. It stands in for a measured file so that the example shows the path a
measured one takes; its numbers are those of a generated track, not of a real one.

Columns: x [m] from the deck's start (the track before the deck negative), z_left, z_right
[mm] (positive down) and y_left, y_right [mm] (positive to the right), every 0.25 m from 120 m
before the deck to 520 m after its start: room for the 3D model's default 100 m approaches (the
example runs 50 m), the 15 m span and the HSLM-A5's 390 m from its first axle to its last.

Run: python make_rails.py  (writes rails.csv next to this script)
"""

from pathlib import Path

import numpy as np

from eurocheck.ttbi.irregularity import PROFILE_CLASSES
from eurocheck.ttbi.rail_irregularity import rail_profiles

SEED = 2026
STEP = 0.25  # [m] a measuring car's typical sampling
START, END = -120.0, 520.0  # [m]


def write(path: Path):
    """Write the file to `path`; returns the realisation's sigmas (rail_irregularity.ComponentSigma)."""
    x = np.arange(START, END + 0.5 * STEP, STEP)
    rails = rail_profiles(PROFILE_CLASSES["d51-alert-limit"], x, seed=SEED)
    rows = np.column_stack([rails.x, *(1e3 * r for r in (rails.z_left, rails.z_right, rails.y_left, rails.y_right))])
    header = "x [m],z_left [mm],z_right [mm],y_left [mm],y_right [mm]"
    np.savetxt(path, rows, fmt=["%.2f", "%.4f", "%.4f", "%.4f", "%.4f"], delimiter=",", header=header, comments="")
    return rails.sigmas


def main() -> None:
    for s in write(Path(__file__).with_name("rails.csv")):
        print(f"{s.component}: sigma {1e3 * s.measured:.3f} mm (target {1e3 * s.target:.2f} mm)" if s.target else f"{s.component}: sigma {1e3 * s.measured:.3f} mm")


if __name__ == "__main__":
    main()
