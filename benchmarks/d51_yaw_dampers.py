"""Does a yaw damper change D5.1's 3D running-safety figures? examples/d51-slab-25m-3d at 390 km/h
(its two high-quality realisations, rigid rails, the 1:40 cone), HSLM-A3 as in the catalogue
(D5.1 Tables 6-10 give no yaw damper) and with a linear yaw damper on every bogie, one each side
1.3 m from the axis at the secondary suspension's height [assumed]: the maxima of the unloading,
Nadal and the sum of guiding forces while on the deck, and the train's linear critical speed with
this wheel-rail pair (ttbi.critical_speed, searched up to 1.5 x 390 km/h).

With `--s1002-alert-limit`: the same with S1002 wheels on the 60E1 rails (inclined 1:40) on the
alert-limit track with D5.1's slab track (track "ballastless"), yaw damping 250 and 1000 kN s/m:
does a real wheel profile, with dampers enough to run, bring Nadal near D5.1 Table 12's 0.12?

A sensitivity run, not a timing: the catalogue trains take no yaw damper through bridge.toml, so
the script replaces vehicles.HSLM_3D before the example is loaded. Run as
`python benchmarks/d51_yaw_dampers.py [--s1002-alert-limit]` (one to two minutes per damper value,
one core).
"""

from __future__ import annotations

import dataclasses
import tempfile
from pathlib import Path

EXAMPLE = Path(__file__).resolve().parent.parent / "examples" / "d51-slab-25m-3d" / "bridge.toml"
#: linear yaw damping per damper [N s/m]; 0: the catalogue's vehicles
DAMPING = (0.0, 250e3, 1000e3)
SEMI_SPACING = 1.3  # [m] [assumed]


def at_390_kmh(folder: Path, s1002_alert_limit: bool = False) -> Path:
    """The example restricted to 390 km/h (with S1002 wheels on the alert-limit slab track)."""
    text = EXAMPLE.read_text(encoding="utf-8")
    changes = [('speed_min = "380 km/h"', 'speed_min = "390 km/h"'), ('speed_max = "400 km/h"', 'speed_max = "390 km/h"')]
    if s1002_alert_limit:
        changes += [
            ('irregularity = "d51-high-quality"', 'irregularity = "d51-alert-limit"'),
            ('track = "none"', 'track = "ballastless"'),
            ('wheel = "conical"\nconicity = "1:40"\nflange_angle = "70 deg"\n', 'wheel = "S1002"\n'),
        ]
    for old, new in changes:
        if old not in text:
            raise SystemExit(f"{EXAMPLE}: the text {old!r} is no longer there; update this script")
        text = text.replace(old, new)
    path = folder / "bridge.toml"
    path.write_text(text, encoding="utf-8")
    return path


def maxima(path: Path, yaw_damping: float) -> tuple[float, float, float, str]:
    from eurocheck import analysis
    from eurocheck.config.loader import load
    from eurocheck.ttbi import vehicles

    catalogue = vehicles.HSLM_3D
    if yaw_damping > 0.0:
        damper = vehicles.Stage3D(0.0, 0.0, yaw_damping, 0.0, SEMI_SPACING, catalogue.secondary.height)
        vehicles.HSLM_3D = dataclasses.replace(catalogue, yaw_damper=damper)
    try:
        result = analysis.run(load(path), workers=1)
    finally:
        vehicles.HSLM_3D = catalogue
    ttbi = result.trains[0].ttbi
    values = ttbi.running_safety.values
    hunting = result.vehicle_critical_speeds[0]
    critical = f"{3.6 * hunting.speed:.0f} km/h" if hunting.speed is not None else hunting.finding
    return float(ttbi.wheel_unloading.max()), float(values["nadal"].max()), float(values["guiding_force_sum"].max()), critical


def main() -> None:
    import sys

    s1002_alert_limit = "--s1002-alert-limit" in sys.argv[1:]
    with tempfile.TemporaryDirectory() as folder:
        path = at_390_kmh(Path(folder), s1002_alert_limit)
        print("yaw damping [kN s/m per damper] | unloading | Nadal Y/Q | sum Y (2 m) [kN] | critical speed")
        for c in DAMPING[1:] if s1002_alert_limit else DAMPING:
            unloading, nadal, guiding, critical = maxima(path, c)
            print(f"{c / 1e3:>31.0f} | {unloading:9.4f} | {nadal:9.4f} | {guiding / 1e3:16.2f} | {critical}")


if __name__ == "__main__":
    main()
