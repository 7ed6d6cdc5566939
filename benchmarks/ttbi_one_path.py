"""What stands between the vertical-plane TTBI and "one path" (issue 10) on a track: the 3D
track kernel on a vertical-plane vehicle, against the vertical track kernel it would replace.

On rigid rails (track "none") the vertical-plane crossing is already the 3D kernel with the
lateral freedoms absent (`simulate.crossing` calls `crossing3d`); this prints its CPU time. On
D5.1's slab track: `simulate.crossing` (the vertical track kernel, `_track_kernel`) against
`crossing3d` given the same train with its lateral, roll and yaw freedoms absent
(`crossing3d.from_vertical`), flat treads with half the Hertz constant on each of a wheelset's two
wheels (`crossing3d.flat_contact`), the level profile on both rails, the same time step and the
track started at rest as the vertical model starts it. Case 1 of `ttbi_crossing.py` (D5.1 25 m
slab bridge, 3 modes, the full HSLM-A3 as vehicles, 46 wheelsets, D5.1 alert-limit level profile,
390 km/h, 100 m approaches). It prints the CPU time of each (after a first run that loads the
kernels) and how far the wheelset forces and the deck acceleration differ.
`python benchmarks/ttbi_one_path.py` (about a minute, one core).
"""

from __future__ import annotations

import time

import numpy as np

from eurocheck.bridges.continuous import Section, continuous_bridge
from eurocheck.ttbi.crossing3d import Bridge3D, RailIrregularities, crossing3d, flat_contact, from_vertical
from eurocheck.ttbi.simulate import WHEEL_RADIUS, crossing, hertz_constant
from eurocheck.ttbi.sweep import profiles
from eurocheck.ttbi.track import ballastless_d51
from eurocheck.ttbi.vehicles import hslm_vehicle_train

SPEED = 390 / 3.6  # [m/s]
APPROACH = 100.0  # [m]


def cpu_time(run):
    """The second run's result and CPU time [s] (the first loads the kernels)."""
    run()
    start = time.process_time()
    result = run()
    return result, time.process_time() - start


def main() -> None:
    bridge = continuous_bridge((25.0,), (Section(0.0, 25.0, 152e9, 33_100.0),), 0.01, n_modes=3)
    train = hslm_vehicle_train("HSLM-A3")
    (profile,), _, _ = profiles("d51-alert-limit", 1, 1, -APPROACH, 25.0 + APPROACH + train.length + 1.0)
    zero = np.zeros_like(profile.r)
    rails = RailIrregularities(profile.x0, profile.dx, profile.r, profile.r, zero, zero)
    vehicle = from_vertical(train, 0.75, WHEEL_RADIUS)
    contact = flat_contact(0.5 * hertz_constant(WHEEL_RADIUS), WHEEL_RADIUS)
    _, rigid_rails_cpu = cpu_time(lambda: crossing(bridge, train, SPEED, [12.5], profile, APPROACH))
    print(f"rigid rails: the vertical-plane crossing (3D kernel) {rigid_rails_cpu:.2f} s CPU")
    track = ballastless_d51()
    reference, vertical_cpu = cpu_time(lambda: crossing(bridge, train, SPEED, [12.5], profile, APPROACH, track=track))
    result, cpu_3d = cpu_time(lambda: crossing3d(Bridge3D.from_modal(bridge), vehicle, contact, SPEED, [12.5], rails, approach=APPROACH, time_step=reference.time_step, track=track, track_moving_start=False))
    wheelsets = result.Q[0::2] + result.Q[1::2]
    n = min(wheelsets.shape[1], reference.wheel_forces.shape[1])
    forces = np.abs(wheelsets[:, :n] - reference.wheel_forces[:, :n]).max() / reference.wheel_forces.max()
    deck = np.abs(result.deck_vertical_acceleration).max() / np.abs(reference.deck_acceleration).max() - 1.0
    print(f"slab track: vertical track kernel {vertical_cpu:.2f} s CPU, 3D track kernel {cpu_3d:.2f} s CPU ({cpu_3d / vertical_cpu:.1f} x); "
          f"wheelset forces differ by {forces:.1e} of the largest, the deck acceleration's maximum by {deck:+.1e}")  # fmt: skip

if __name__ == "__main__":
    main()
