"""At which frequency do the deck and its lateral wheel load vibrate in examples/seed001-truss-3d?

The example's README explains its lateral resonance at 80 km/h (seed 001: 90 km/h) as the
coincidence of the truss's loaded lateral frequency (1.76 Hz, seed eq. 8) with the frequency of
the cars' lateral motion. This script checks that: at each speed it runs the example's crossing
and prints the dominant frequency of the midspan lateral deck acceleration and of the sum of the
lateral wheel forces on the deck, while any wheel is on it, next to the rigid truck's kinematic
frequency V / 13.07 m (README).

The dominant frequency is the largest peak of the Hann-windowed spectrum (scipy.signal.periodogram)
of the record, zero-padded to 0.01 Hz bins. A record lasts 111 m of travel (the span and the
55.7 m train: 5 s at 80 km/h), so the resolution is about 0.2 Hz there.
A check of a mechanism, not a timing: `python benchmarks/seed001_lateral_spectrum.py` (about 15 s,
one core).
"""

from __future__ import annotations

import tempfile
from pathlib import Path

import numpy as np

EXAMPLE = Path(__file__).resolve().parent.parent / "examples" / "seed001-truss-3d" / "bridge.toml"
SPEEDS_KMH = (60.0, 70.0, 80.0, 90.0, 100.0)
KINEMATIC_WAVELENGTH = 13.07  # [m], README (2): a rigid truck's kinematic wavelength on this pair
LOADED_FREQUENCY = 1.76  # [Hz], seed 001 eq. 8


def dominant_frequency(values: np.ndarray, dt: float) -> float:
    """The frequency [Hz] of the largest peak of the record's spectrum (mean removed)."""
    import scipy.signal

    n_fft = max(values.size, int(round(1.0 / (0.01 * dt))))
    f, power = scipy.signal.periodogram(values - values.mean(), fs=1.0 / dt, window="hann", nfft=n_fft)
    return float(f[1:][np.argmax(power[1:])])


def without_search(folder: Path) -> Path:
    """The example without the critical-speed search (the crossings alone), next to its modes file."""
    text = EXAMPLE.read_text(encoding="utf-8")
    if "critical_speed = true" not in text:
        raise SystemExit(f"{EXAMPLE}: 'critical_speed = true' is no longer there; update this script")
    text = text.replace("critical_speed = true", "critical_speed = false").replace('modes_file = "truss_modes_3d.csv"', f'modes_file = "{(EXAMPLE.parent / "truss_modes_3d.csv").as_posix()}"')
    path = folder / "bridge.toml"
    path.write_text(text, encoding="utf-8")
    return path


def main() -> None:
    from eurocheck.analysis import ttbi_plan
    from eurocheck.config.loader import load
    from eurocheck.ttbi.model3d import with_irregularities
    from eurocheck.ttbi.outcome3d import crossing_maxima_3d, wheel_positions

    with tempfile.TemporaryDirectory() as folder:
        case = load(without_search(Path(folder)))
    (setup,), pieces = ttbi_plan(case)
    profiles = pieces[0][2]  # the one realisation, the same at every speed
    midspan = int(np.argmin(np.abs(setup.points - 27.5)))
    print("speed [km/h] | deck lateral acceleration [Hz] | lateral wheel load on the deck [Hz] | V / 13.07 m [Hz]")
    for kmh in SPEEDS_KMH:
        run = with_irregularities(setup, profiles)
        result, _ = crossing_maxima_3d(run, kmh / 3.6)
        dt = float(result.time[1] - result.time[0])
        positions = wheel_positions(result, run)
        on_deck = (positions >= 0.0) & (positions <= run.bridge.deck_length)
        loaded = on_deck.any(axis=0)  # some wheel on the deck
        deck = dominant_frequency(result.deck_lateral_acceleration[midspan, loaded], dt)
        load = dominant_frequency(np.where(on_deck, result.Y, 0.0).sum(axis=0)[loaded], dt)
        print(f"{kmh:12.0f} | {deck:30.2f} | {load:35.2f} | {kmh / 3.6 / KINEMATIC_WAVELENGTH:16.2f}")
    print(f"loaded lateral frequency (seed 001 eq. 8): {LOADED_FREQUENCY} Hz; the modes file's lateral mode: 2.0 Hz")


if __name__ == "__main__":
    main()
