"""Benchmark of the 3D crossing kernel (issue 10, performance section).

A 25 m simple span with n modes (vertical bending, torsion and lateral bending, sine shapes,
symmetric rails) crossed at 390 km/h from 100 m before to 100 m after it by symmetric 3D test cars
(carbody, two bogies, four wheelsets; tests/test_ttbi_3d_kernel.py `car_3d`, values [assumed]) on
coned wheels with a 70 degree flange, Kalker creep and Shen-Hedrick-Elkins saturation, over
per-rail irregularities (vertical and lateral, wavelengths 3-25 m, 1.0 mm rms vertical and 0.7 mm lateral, amplitudes growing as the wavelength squared [assumed]).
Reports the first call (the compile, or the load from numba's cache: run with NUMBA_CACHE_DIR set
to an empty folder to time the compile), then best-of-N wall and process CPU time after it, and the
cost's growth with cars, modes and the time step. The issue's target: the full HSLM-A3 (46 wheelsets;
12 test cars = 48 wheelsets) on the D5.1 25 m bridge under 20 s after compilation.
"""

from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent.parent / "tests"))

from common import APPROACH, SPEED, timed  # noqa: E402
from eurocheck.bridges.modal import spline_pieces  # noqa: E402
from eurocheck.bridges.continuous import Section, continuous_bridge  # noqa: E402
from eurocheck.ttbi.crossing3d import Bridge3D, RailIrregularities, conical_contact, crossing3d  # noqa: E402
from eurocheck.ttbi.simulate import crossing, hertz_constant  # noqa: E402
from eurocheck.ttbi.vehicles import hslm_vehicle_train  # noqa: E402
from test_ttbi_3d_kernel import K_CREEP, R0, car_3d  # noqa: E402



def bridge(n_modes: int, L: float = 25.0, mass: float = 33.1e3, b: float = 0.75) -> Bridge3D:
    """n_modes sine modes cycling bending, torsion and lateral (D5.1's 25 m slab mass [assumed shapes])."""
    x = np.linspace(0.0, L, 101)
    rows = np.zeros((4, n_modes, x.size))
    frequencies = np.zeros(n_modes)
    for m in range(n_modes):
        kind, order = m % 3, m // 3 + 1
        s = np.sin(order * np.pi * x / L) / np.sqrt(mass * L / 2)
        if kind == 0:
            rows[0, m] = rows[1, m] = s
        elif kind == 1:
            rows[0, m], rows[1, m] = -b * s, b * s
        else:
            rows[2, m] = rows[3, m] = s
        frequencies[m] = (5.4, 9.0, 7.0)[kind] * order**2
    coefficients = np.array([spline_pieces(x, rows[c]).coefficients.transpose(1, 2, 0) for c in range(4)])
    return Bridge3D(2 * np.pi * frequencies, np.full(n_modes, 0.01), x, np.ascontiguousarray(coefficients), L, True)


def irregularities(length: float, seed: int = 1) -> RailIrregularities:
    rng = np.random.default_rng(seed)
    x = np.arange(-APPROACH, length, 0.25)
    ramp = np.clip((x - x[0]) / 20.0, 0.0, 1.0)  # faded in over 20 m from the first wheel's start: no start transient
    wavelengths = np.linspace(3.0, 25.0, 40)
    rails = []
    for sigma in (1.0e-3, 1.0e-3, 0.7e-3, 0.7e-3):
        phases = rng.uniform(0, 2 * np.pi, wavelengths.size)
        # amplitudes growing as the wavelength squared (a displacement PSD falling as the wavenumber^-4)
        r = np.sum(wavelengths**2 * np.sin(2 * np.pi * x[:, None] / wavelengths + phases), axis=1)
        rails.append(sigma * r / r.std() * (3 * ramp**2 - 2 * ramp**3))
    return RailIrregularities(float(x[0]), 0.25, *rails)


def run(cars: int, n_modes: int, step_scale: float = 1.0):
    vehicle = car_3d(cars)
    contact = conical_contact(0.05, R0, hertz_constant(R0), K_CREEP, K_CREEP, k23=0.3, mu=0.3, flange_angle=np.radians(70.0), clearance=0.007)
    deck = bridge(n_modes)
    track = irregularities(2 * APPROACH + deck.deck_length + vehicle.length + 10.0)
    first = crossing3d(deck, vehicle, contact, SPEED, [12.5], track, approach=APPROACH, duration=1e-3)
    return lambda: crossing3d(deck, vehicle, contact, SPEED, [12.5], track, approach=APPROACH, time_step=first.time_step * step_scale)


def vertical_case(repeat: int) -> None:
    """HSLM-A3 (46 wheelsets) on the D5.1 25 m bridge (3 modes), smooth track, 390 km/h: the
    vertical-plane model (`simulate.crossing`: the 3D kernel with the lateral freedoms absent)."""
    d51 = continuous_bridge((25.0,), (Section(0.0, 25.0, 152e9, 33_100.0),), 0.01, n_modes=3)
    train = hslm_vehicle_train("HSLM-A3")
    crossing(d51, train, SPEED, [12.5], approach=APPROACH, duration=1e-3)  # load the kernel
    result, wall, cpu = timed(lambda: crossing(d51, train, SPEED, [12.5], approach=APPROACH), repeat)
    print(f"HSLM-A3 vertical plane: best wall {wall:.2f} s, CPU {cpu:.2f} s (dt {result.time_step * 1e6:.1f} us)")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--repeat", type=int, default=3)
    args = parser.parse_args()
    start = time.perf_counter()
    run(1, 3)()
    print(f"first call (compile or cache load + one 1-car crossing): {time.perf_counter() - start:.1f} s")
    vertical_case(args.repeat)
    for cars, modes, scale in ((1, 10, 1.0), (12, 10, 1.0), (12, 3, 1.0), (12, 30, 1.0), (2, 10, 1.0), (5, 10, 1.0), (12, 10, 0.5)):
        result, wall, cpu = timed(run(cars, modes, scale), args.repeat)
        steps = result.time[-1] / result.time_step
        print(f"{cars:2d} cars ({4 * cars:2d} wheelsets), {modes:2d} modes, dt {result.time_step * 1e6:6.1f} us x{scale}: "
              f"best wall {wall:6.2f} s, CPU {cpu:6.2f} s, {wall / steps * 1e6:6.2f} us/step, max Y/Q {np.max(np.abs(result.Y) / np.maximum(result.Q, 1.0)):.3f}, lift-off steps {result.lift_off_steps.sum()}")  # fmt: skip


if __name__ == "__main__":
    main()
