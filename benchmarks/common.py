"""What the 3D crossing benchmarks share: best-of-N timing and the D5.1 25 m case they cross.

Imported by the scripts in this folder (run as `python benchmarks/NAME.py`, which puts this folder
on sys.path). It imports eurocheck only inside `d51_bridge_and_train`, so that a script may set
NUMBA_CACHE_DIR before numba is imported.
"""

from __future__ import annotations

import time
from pathlib import Path

#: The D5.1 25 m slab bridge (examples/d51-slab-25m-ttbi) with its HSLM-A3, crossed at 390 km/h.
D51_EXAMPLE = Path(__file__).resolve().parent.parent / "examples" / "d51-slab-25m-ttbi" / "bridge.toml"
SPEED = 390 / 3.6  # [m/s]
APPROACH = 100.0  # [m]


def timed(job, repeat: int):
    """job() `repeat` times: its last result, the best wall time and the best CPU time of this
    process [s] (the fair figures on a shared machine)."""
    out, walls, cpus = None, [], []
    for _ in range(repeat):
        wall, cpu = time.perf_counter(), time.process_time()
        out = job()
        walls.append(time.perf_counter() - wall)
        cpus.append(time.process_time() - cpu)
    return out, min(walls), min(cpus)


def d51_bridge_and_train():
    """(case, modal bridge, vehicle train) of D51_EXAMPLE."""
    from eurocheck.bridges.build import build_bridge
    from eurocheck.config.loader import load

    case = load(D51_EXAMPLE)
    return case, build_bridge(case, case.damping)[0].as_modal(), case.vehicles[0]
