"""From a resolved case to every response the checks and the report need."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Callable

import numpy as np

from eurocheck.bridges.simply_supported import (
    SimplySupportedBeam,
    bending_stiffness_from_frequency,
    modes_up_to,
    natural_frequency,
)
from eurocheck.codes import en1991_2
from eurocheck.config.loader import Case, Damping
from eurocheck.solver.moving_load import SweepResult, TimeHistory, sweep, time_history, time_step_for
from eurocheck.solver.static import StaticMaximum, lm71_deflection, train_static_maxima
from eurocheck.trains.axles import AxleTrain

#: Speed step of the refinement around envelope peaks [m/s] (1 km/h).
REFINEMENT_STEP = 1.0 / 3.6
#: Local peaks of a train's acceleration envelope at least this fraction of its maximum are refined.
REFINEMENT_PEAK_FRACTION = 0.7


@dataclass(frozen=True)
class TrainResponse:
    """One train over the speeds: dynamic maxima, quasi-static maxima and phi'_dyn."""

    train: AxleTrain
    sweep: SweepResult
    static_displacement: np.ndarray  # per output point, same modes at rest [m]
    phi_dyn: float  # max over speeds and points of max|y_dyn| / y_stat - 1 [-]
    phi_dyn_speed: float  # [m/s]
    static_deflection_exact: float  # largest static deflection at the output points, beam formula [m]


@dataclass(frozen=True)
class Lm71Response:
    """Static deflection under alpha x Phi x LM71, and the factors [m], [-]."""

    deflection: float
    basic: StaticMaximum
    alpha: float
    Phi: float
    Phi_name: str
    L_Phi: float


@dataclass(frozen=True)
class AnalysisResult:
    case: Case
    beam: SimplySupportedBeam
    n0: float  # first natural frequency [Hz]
    n3: float  # third natural frequency [Hz]
    frequency_limit: float  # max(30 Hz, 1.5 n0, n3) [Hz]
    damping: Damping
    trains: tuple[TrainResponse, ...]
    lm71: Lm71Response
    histories: dict[str, TimeHistory]  # governing time histories by response name
    notes: tuple[str, ...]
    phi_double_prime: float  # EN 1991-2 Annex C, track irregularities, v > 22 m/s [-]

    def design_factor(self, response: TrainResponse) -> float:
        """1 + phi'_dyn + phi''/2 for a train (EN 1991-2 6.4.6.5(3)) [-]."""
        return 1.0 + response.phi_dyn + 0.5 * self.phi_double_prime

    @property
    def max_mode_frequency(self) -> float:
        return float(self.beam.frequencies.max())

    @property
    def first_omitted_mode_frequency(self) -> float:
        """Frequency of the next mode after the retained ones [Hz]."""
        beam = self.beam
        return float(natural_frequency(int(beam.mode_numbers.max()) + 1, beam.span, beam.bending_stiffness, beam.mass_per_length))


def build_beam(case: Case, damping: Damping) -> tuple[SimplySupportedBeam, float, float, float]:
    """The modal beam, n0, n3 and the EN 1990 A2 frequency limit [Hz]."""
    EI = case.bending_stiffness
    if EI is None:
        EI = bending_stiffness_from_frequency(case.natural_frequency, case.span, case.mass_per_length)
    n0 = float(natural_frequency(1, case.span, EI, case.mass_per_length))
    n3 = float(natural_frequency(3, case.span, EI, case.mass_per_length))
    limit = en1991_2.acceleration_frequency_limit(n0, n3)
    modes = np.arange(1, case.modes + 1) if case.modes is not None else modes_up_to(case.span, EI, case.mass_per_length, limit)
    beam = SimplySupportedBeam(case.span, case.mass_per_length, EI, modes, np.full(modes.size, damping.ratio))
    return beam, n0, n3, limit


def _refinement_speeds(result: SweepResult, case: Case) -> np.ndarray:
    envelope = result.acceleration_max.max(axis=1)
    speeds = result.speeds
    peak = envelope.max()
    extra = []
    for i in range(speeds.size):
        left = envelope[i - 1] if i > 0 else -np.inf
        right = envelope[i + 1] if i < speeds.size - 1 else -np.inf
        if envelope[i] >= left and envelope[i] >= right and envelope[i] >= REFINEMENT_PEAK_FRACTION * peak:
            around = speeds[i] + REFINEMENT_STEP * np.arange(-np.floor(case.speed_step / REFINEMENT_STEP), np.floor(case.speed_step / REFINEMENT_STEP) + 1)
            extra.append(around)
    if not extra:
        return np.empty(0)
    candidates = np.unique(np.concatenate(extra))
    candidates = candidates[(candidates >= case.speed_min - 1e-9) & (candidates <= case.speed_max + 1e-9)]
    return candidates[np.min(np.abs(candidates[:, None] - speeds[None, :]), axis=1) > 1e-6]


def _merge(a: SweepResult, b: SweepResult) -> SweepResult:
    order = np.argsort(np.concatenate([a.speeds, b.speeds]), kind="stable")

    def cat(name):
        return np.concatenate([getattr(a, name), getattr(b, name)])[order]

    return SweepResult(
        train=a.train,
        speeds=cat("speeds"),
        points=a.points,
        displacement_max=cat("displacement_max"),
        displacement_time=cat("displacement_time"),
        acceleration_max=cat("acceleration_max"),
        acceleration_time=cat("acceleration_time"),
        free_vibration_complete=cat("free_vibration_complete"),
        time_step=a.time_step,
    )


def _train_response(beam: SimplySupportedBeam, case: Case, train: AxleTrain, speeds: np.ndarray, points: np.ndarray) -> TrainResponse:
    result = sweep(beam, train, speeds, points)
    if case.resonance_refinement:
        extra = _refinement_speeds(result, case)
        if extra.size:
            result = _merge(result, sweep(beam, train, extra, points, time_step=result.time_step))
    static = train_static_maxima(beam, train, points)
    ratio = result.displacement_max / static[None, :]
    i, k = np.unravel_index(np.argmax(ratio), ratio.shape)
    exact = float(train_static_maxima(beam, train, points, exact=True).max())
    return TrainResponse(train, result, static, float(ratio[i, k] - 1.0), float(result.speeds[i]), exact)


def lm71_response(case: Case, beam: SimplySupportedBeam) -> Lm71Response:
    basic = lm71_deflection(case.span, beam.bending_stiffness)
    L_Phi = en1991_2.L_Phi_simply_supported(case.span)
    if case.maintenance == "careful":
        Phi, name = en1991_2.Phi_2(L_Phi), "Phi2"
    else:
        Phi, name = en1991_2.Phi_3(L_Phi), "Phi3"
    alpha = case.classification_factor
    return Lm71Response(alpha * Phi * basic.value, basic, alpha, Phi, name, L_Phi)


def run(case: Case, progress: Callable[[str], None] | None = None) -> AnalysisResult:
    """Run the moving-load sweep for every train, the static responses and the governing histories.

    `progress`, if given, is called with each train's name once its sweep is done.
    """
    damping = case.damping
    beam, n0, n3, limit = build_beam(case, damping)
    speeds = case.speeds()
    points = np.asarray(case.output_points)
    notes = []
    responses = []
    for train in case.trains:
        responses.append(_train_response(beam, case, train, speeds, points))
        if progress is not None:
            progress(train.name)
    incomplete = [r.train.name for r in responses if not r.sweep.free_vibration_complete.all()]
    if incomplete:
        notes.append(
            "free vibration after the trains left was followed for 50 fundamental periods and could still exceed the "
            f"maxima found ({', '.join(incomplete)}); with so little damping the maxima are lower bounds"
        )
    next_mode = float(natural_frequency(int(beam.mode_numbers.max()) + 1, case.span, beam.bending_stiffness, case.mass_per_length))
    if next_mode <= limit:
        notes.append(
            f"analysis.modes = {case.modes} leaves out the mode at {next_mode:.2f} Hz, within the {limit:.2f} Hz "
            "that EN 1990 A2.4.4.2.1(4)P asks the analysis to include"
        )
    histories = {}
    acc = max(responses, key=lambda r: r.sweep.acceleration_max.max())
    i, _ = np.unravel_index(np.argmax(acc.sweep.acceleration_max), acc.sweep.acceleration_max.shape)
    # four times the solver's sampling: smooth curves in the report
    histories["deck_acceleration_z"] = time_history(beam, acc.train, acc.sweep.speeds[i], points, time_step_for(beam, acc.sweep.speeds[i]) / 4)
    dis = max(responses, key=lambda r: r.sweep.displacement_max.max())
    i, _ = np.unravel_index(np.argmax(dis.sweep.displacement_max), dis.sweep.displacement_max.shape)
    histories["deck_displacement_z"] = time_history(beam, dis.train, dis.sweep.speeds[i], points, time_step_for(beam, dis.sweep.speeds[i]) / 4)
    return AnalysisResult(
        case=case,
        beam=beam,
        n0=n0,
        n3=n3,
        frequency_limit=limit,
        damping=damping,
        trains=tuple(responses),
        lm71=lm71_response(case, beam),
        histories=histories,
        notes=tuple(notes),
        phi_double_prime=en1991_2.phi_double_prime(case.speed_max, en1991_2.L_Phi_simply_supported(case.span), n0),
    )
