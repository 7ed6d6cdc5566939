"""From a resolved case to every response the checks and the report need."""

from __future__ import annotations

import dataclasses
import itertools
import math
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Callable

import numpy as np

from eurocheck import parallel_map
from eurocheck.bridges.build import build_bridge, torsional_modes, vertical_bending_modes
from eurocheck.bridges.imported import lateral_modes
from eurocheck.bridges.model import BridgeModel, NotAvailable
from eurocheck.bridges.simply_supported import SimplySupportedBeam
from eurocheck.codes import en1991_2
from eurocheck.config.loader import Case, Damping
from eurocheck.coverage import coverage_gaps, low_speed_gap, span_gap, speed_gap
from eurocheck.pn_response import PolishResponse, dead_load_deflection, polish_response
from eurocheck.solver.deck_ends import DeckEndResponse, deck_end_response
from eurocheck.solver.horizontal import HorizontalResponse, horizontal_response
from eurocheck.solver.moving_load import SweepResult, TimeHistory
from eurocheck.static_response import Lm71Response, determinant_length, lm71_response
from eurocheck.trains.axles import AxleTrain

if TYPE_CHECKING:
    from eurocheck.ttbi.sweep import TTBIEnvelope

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
    static_deflection_exact: float  # largest static deflection at the output points, full static model [m]
    ttbi: TTBIEnvelope | None = None  # wheel and carbody maxima, method = "ttbi"
    deck_held: bool = False  # ttbi.bridge = "rigid": the deck was held rigid, its sweep holds no response

    @property
    def loaded(self) -> np.ndarray:
        """Per speed: a crossing loaded the deck (False where every TTBI crossing failed: the
        maxima there are zeros, not responses)."""
        return np.ones(self.sweep.speeds.size, dtype=bool) if self.ttbi is None else self.ttbi.loaded

    @property
    def deck_computed(self) -> np.ndarray:
        """Per speed: the sweep holds a deck response (loaded, and the deck not held rigid)."""
        return self.loaded & (not self.deck_held)

    def speed_maxima(self, attribute: str) -> np.ndarray:
        """Per speed the largest of the sweep's `attribute` ("acceleration_max", "displacement_max")
        over the output points; NaN where the sweep holds no deck response."""
        return np.where(self.deck_computed, getattr(self.sweep, attribute).max(axis=1), np.nan)


@dataclass(frozen=True)
class AnalysisResult:
    case: Case
    bridge: BridgeModel
    n0: float  # first natural frequency [Hz]
    n3: float | None  # third natural frequency [Hz], None when the model has fewer modes
    frequency_limit: float  # max(30 Hz, 1.5 n0, n3) [Hz]
    damping: Damping
    trains: tuple[TrainResponse, ...]
    lm71: Lm71Response
    histories: dict[str, TimeHistory]  # governing time histories by response name
    notes: tuple[str, ...]
    phi_double_prime: float  # EN 1991-2 Annex C, track irregularities, v > 22 m/s [-]
    dynamic_analysis: en1991_2.DynamicAnalysisDecision | None = None  # EN 1991-2 Figure 6.9
    pn: PolishResponse | None = None
    ttbi_governing: dict | None = None  # "deck_acceleration", "wheel_unloading" (and in 3D ttbi.sweep.GOVERNED_SAFETY): (train, speed, realisation, CrossingResult, Profile)
    ttbi_step_check: dict | None = None  # the governing crossing again with half the time step
    #: 3D TTBI with ttbi.critical_speed: each vehicle train's linear critical speed (eurocheck.ttbi.hunting)
    vehicle_critical_speeds: tuple = ()
    dead_load_deflection: float | None = None  # midspan of the longest span [m]
    dead_load_reason: str = ""
    deck_ends: DeckEndResponse | None = None  # EN 1991-2 6.5.4.5.2 delta_H, delta_V per deck end
    horizontal: HorizontalResponse | None = None  # EN 1990 A2.4.4.2.4 lateral deflection, angle change
    #: response quantity: why its values do not cover what the checks need (speeds, spans, a
    #: loaded deck); the values found can show a FAIL, never a PASS
    coverage_gaps: dict[str, str] = field(default_factory=dict)

    @property
    def beam(self) -> SimplySupportedBeam | None:
        return self.bridge.beam

    def design_factor(self, response: TrainResponse) -> float:
        """1 + phi'_dyn + phi''/2 for a train (EN 1991-2 6.4.6.5(3)) [-]."""
        return 1.0 + response.phi_dyn + 0.5 * self.phi_double_prime

    @property
    def max_mode_frequency(self) -> float:
        return float(self.bridge.frequencies.max())

    @property
    def first_omitted_mode_frequency(self) -> float:
        """Frequency of the next mode after the retained ones [Hz]; NotAvailable when unknown."""
        if self.bridge.next_frequency is None:
            raise NotAvailable(
                f"the modes given end at {self.max_mode_frequency:.2f} Hz: nothing shows that no mode up to "
                f"max(30 Hz, 1.5 n0, n3) = {self.frequency_limit:.2f} Hz is missing"
            )
        return float(self.bridge.next_frequency)

    def annex_c_factor(self, train: AxleTrain) -> float | None:
        """EN 1991-2 Annex C dynamic factor of a real train at the line speed:
        1 + phi' + phi'' (standard maintenance) or 1 + phi' + phi''/2 (careful) [-];
        None for the HSLM trains, which Annex C does not cover."""
        if train.name.startswith("HSLM-"):
            return None
        L_Phi = self.lm71.L_Phi
        K = en1991_2.K_annex_c(self.case.max_speed, L_Phi, self.n0)
        share = 0.5 if self.case.maintenance == "careful" else 1.0
        return 1.0 + en1991_2.phi_prime(K) + share * en1991_2.phi_double_prime(self.case.max_speed, L_Phi, self.n0)

    def resonance_speeds(self, train: AxleTrain, orders: int = 4) -> list[float]:
        """v_i = n0 d / i for the train's regular spacing d, i = 1 ... orders [m/s] (empty without d)."""
        if train.coach_length is None:
            return []
        return [en1991_2.resonance_speed(self.n0, train.coach_length, i) for i in range(1, orders + 1)]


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


def _governing_value(response: TrainResponse, key: str) -> float:
    """The train's largest value of the quantity whose crossing `key` names (sweep.governing)."""
    if key == "wheel_unloading":
        return float(response.ttbi.wheel_unloading.max())
    from eurocheck.ttbi.sweep import GOVERNED_SAFETY

    if key in GOVERNED_SAFETY:  # a 3D running-safety maximum (NaN where a wheel lifted off: never governs)
        return float(np.nanmax(response.ttbi.running_safety.values[key], initial=-np.inf))
    return float(response.sweep.acceleration_max.max())


def _ttbi_responses(bridge: BridgeModel, case: Case, speeds: np.ndarray, points: np.ndarray, workers: int, progress) -> tuple[list[TrainResponse], dict]:
    """Every train's crossings, one piece per train, speed and realisation (in that order,
    whatever the number of workers), merged train by train; and the governing crossings."""
    from eurocheck.ttbi import sweep as ttbi  # the TTBI stack (numba kernels, scipy) only for method = "ttbi"

    settings = case.ttbi
    setups, runs, pieces = _ttbi_plan(bridge, case, speeds, points)
    responses, governing = [], {}
    with parallel_map.ordered_results(crossing_piece, setups, pieces, _workers_for(case, workers, len(pieces))) as outcomes:
        for k, (train, (profiles, sigmas, target)) in enumerate(zip(case.trains, runs)):
            mine = itertools.islice(outcomes, speeds.size * len(profiles))
            result = ttbi.ttbi_envelope(case.vehicles[k].name, setups[k].points, speeds, profiles, sigmas, target, settings.irregularity, settings.seed, mine)
            response = _ttbi_train_response(bridge, train, result, points, held=settings.bridge == "rigid")
            for key, found in result.governing.items():
                value = _governing_value(response, key)
                if found is not None and (key not in governing or value > governing[key][0]):
                    governing[key] = (value, train.name, *found)
            responses.append(response)
            if progress is not None:
                progress(train.name)
    return responses, governing


def ttbi_plan(case: Case) -> tuple[tuple, list]:
    """The case's TTBI crossings as its sweep runs them: (setups, pieces), one piece per train,
    speed and realisation in that order; crossing_piece(setups, piece) computes one. A study's
    cluster computes them as tasks of their own (eurocheck.study.compute.crossing)."""
    bridge, *_ = build_bridge(case, case.damping)
    setups, _, pieces = _ttbi_plan(bridge, case, case.speeds(), np.asarray(case.output_points))
    return setups, pieces


def _ttbi_plan(bridge: BridgeModel, case: Case, speeds: np.ndarray, points: np.ndarray) -> tuple[tuple, list, list]:
    """Per vehicle its setup and profiles (realisations, sigmas, target); every crossing's piece."""
    from eurocheck.ttbi.outputs import coupled_bridge

    setups, runs = (_ttbi_3d_setups if case.ttbi.model == "3d" else _ttbi_vertical_setups)(coupled_bridge(case, bridge), case, points)
    pieces = [(k, float(v), profile) for k, (profiles, _, _) in enumerate(runs) for v in speeds for profile in profiles]
    return setups, runs, pieces


def _ttbi_vertical_setups(modal, case: Case, points: np.ndarray):
    """Per vehicle, the vertical-plane crossing setup and its profiles (realisations, sigmas, target)."""
    from eurocheck.ttbi import sweep as ttbi
    from eurocheck.ttbi.outputs import track_model

    s = case.ttbi
    setups = tuple(ttbi.crossing_setup(modal, vehicle, points, s.approach, s.contact == "rigid", track_model(s.track)) for vehicle in case.vehicles)
    runs = [ttbi.sweep_profiles(modal, v, s.irregularity, s.realisations, s.seed, s.approach, case.measured_profile) for v in case.vehicles]
    return setups, runs


def _ttbi_3d_setups(modal, case: Case, points: np.ndarray):
    """Per vehicle, the 3D crossing setup (contact tables built once per wheel-rail pair) and its
    per-rail realisations."""
    from eurocheck.ttbi.model3d import curve_of, setup_3d, sweep_profiles_3d
    from eurocheck.ttbi.outputs import track_model

    s = case.ttbi
    setups = tuple(setup_3d(vehicle, modal, case.wheel_rail, None, points, s.approach, curve_of(s), track_model(s.track)) for vehicle in case.vehicles)
    runs = [sweep_profiles_3d(modal, v, s.irregularity, s.realisations, s.seed, s.approach, case.measured_rails) for v in case.vehicles]
    return setups, runs


def crossing_piece(setups, piece):
    """One TTBI crossing: (train index, speed [m/s], profile); runs in a worker process."""
    from eurocheck.ttbi.sweep import CrossingSetup, crossing_outcome

    k, speed, profile = piece
    if isinstance(setups[k], CrossingSetup):
        return crossing_outcome(setups[k], speed, profile)
    from eurocheck.ttbi.outcome3d import crossing_outcome_3d

    return crossing_outcome_3d(setups[k], speed, profile)


def _ttbi_train_response(bridge: BridgeModel, train: AxleTrain, result, points: np.ndarray, held: bool) -> TrainResponse:
    """`held`: the deck held rigid (ttbi.bridge = "rigid"), so that no deck response exists."""
    static = bridge.train_static_maxima(train, points, modal=True)
    exact = float(bridge.train_static_maxima(train, points, modal=False).max())
    computed = result.envelope.loaded & (not held)
    if not computed.any():  # no deck response: phi'_dyn is not computed (NaN), not -1
        return TrainResponse(train, result.sweep, static, math.nan, math.nan, exact, result.envelope, held)
    ratio = np.where(computed[:, None], result.sweep.displacement_max / static[None, :], -np.inf)
    i, _ = np.unravel_index(np.argmax(ratio), ratio.shape)
    return TrainResponse(train, result.sweep, static, float(ratio.max() - 1.0), float(result.sweep.speeds[i]), exact, result.envelope, held)


def _moving_load_responses(bridge: BridgeModel, case: Case, speeds: np.ndarray, points: np.ndarray, workers: int, progress) -> list[TrainResponse]:
    """Every train's sweep, one piece per train (whatever the number of workers), in train order."""
    context = (_dynamics_only(bridge), case, speeds, points)
    responses = []
    with parallel_map.ordered_results(_train_sweep, context, range(len(case.trains)), _workers_for(case, workers, len(case.trains))) as sweeps:
        for train, result in zip(case.trains, sweeps):
            responses.append(_train_response(bridge, train, result, points))
            if progress is not None:
                progress(train.name)
    return responses


def _dynamics_only(bridge: BridgeModel) -> BridgeModel:
    """The bridge for the moving-load sweeps: its modes without the static callables of a
    continuous or imported model (not needed there, and they would not travel to a worker)."""
    modal = None if bridge.modal is None else dataclasses.replace(bridge.modal, static_flexibility=None, end_rotation=None)
    return dataclasses.replace(bridge, modal=modal, _cache={})


def _train_sweep(context, k: int) -> SweepResult:
    """Train k's moving-load sweep, refined around its resonance peaks; runs in a worker process."""
    bridge, case, speeds, points = context
    train = case.trains[k]
    result = bridge.sweep(train, speeds, points)
    if case.resonance_refinement:
        extra = _refinement_speeds(result, case)
        if extra.size:
            result = _merge(result, bridge.sweep(train, extra, points, time_step=result.time_step))
    return result


def _train_response(bridge: BridgeModel, train: AxleTrain, result: SweepResult, points: np.ndarray) -> TrainResponse:
    static = bridge.train_static_maxima(train, points, modal=True)
    ratio = result.displacement_max / static[None, :]
    i, k = np.unravel_index(np.argmax(ratio), ratio.shape)
    exact = float(bridge.train_static_maxima(train, points, modal=False).max())
    return TrainResponse(train, result, static, float(ratio[i, k] - 1.0), float(result.speeds[i]), exact)


def _workers_for(case: Case, requested: int, pieces: int) -> int:
    """The workers a sweep of `pieces` gets: 1 (serial) unless more are requested and the
    estimated work outweighs the workers' start-up (eurocheck.parallel_map.worker_count)."""
    if requested <= 1 or pieces <= 1:
        return 1
    from eurocheck import cost

    return parallel_map.worker_count(requested, pieces, cost.estimate(case).work)


def run(case: Case, progress: Callable[[str], None] | None = None, workers: int | None = None) -> AnalysisResult:
    """Run the moving-load sweep for every train, the static responses and the governing histories.

    `progress`, if given, is called with each train's name once its sweep is done. `workers`:
    processes for the sweeps (None: as `eurocheck.parallel_map.configure` set, 1 unless the
    command line's --workers did); the results are the same bit for bit with any number.
    """
    damping = case.damping
    bridge, n0, n3, limit = build_bridge(case, damping)
    speeds = case.speeds()
    points = np.asarray(case.output_points)
    notes = []
    governing: dict = {}
    workers = parallel_map.configured_workers() if workers is None else workers
    if case.method == "ttbi":
        responses, governing = _ttbi_responses(bridge, case, speeds, points, workers, progress)
    else:
        responses = _moving_load_responses(bridge, case, speeds, points, workers, progress)
    incomplete = [r.train.name for r in responses if not r.sweep.free_vibration_complete.all()]
    if incomplete:
        notes.append(
            "free vibration after the trains left was followed for 50 fundamental periods and could still exceed the "
            f"maxima found ({', '.join(incomplete)}); with so little damping the maxima are lower bounds"
        )
    if bridge.next_frequency is not None and bridge.next_frequency <= limit:
        notes.append(
            f"analysis.modes = {case.modes} leaves out the mode at {bridge.next_frequency:.2f} Hz, within the {limit:.2f} Hz "
            "that EN 1990 A2.4.4.2.1(4)P asks the analysis to include"
        )
    if bridge.next_frequency is None:
        notes.append(f"the modes file holds no mode above {bridge.frequencies.max():.2f} Hz: the frequency range max(30 Hz, 1.5 n0, n3) = {limit:.2f} Hz cannot be shown complete")
    if n3 is None:
        notes.append("the modes file has fewer than three vertical bending modes: n3 is unknown and left out of max(30 Hz, 1.5 n0, n3)")
    notes.extend(_modal_notes(case) if case.bridge_type == "modal" else _torsion_notes(case, bridge))
    if not bridge.influence_exact:
        notes.append(_modal_statics_note(case))
    dynamic = en1991_2.figure_6_9_decision(
        case.max_speed, n0, case.span, _figure_6_9_structure(case), case.maintenance == "careful", case.classification_factor,
        case.track_type == "ballasted", min(en1991_2.zeta_lower_bound(case.material, case.span), 100.0 * damping.ratio),
        case.mass_per_length, bridge.first_torsional_frequency,
    )  # fmt: skip
    L_Phi, L_Phi_source = determinant_length(case, bridge)
    if "verify" in L_Phi_source:
        notes.append(f"determinant length L_Phi = {L_Phi:.2f} m: {L_Phi_source}")
    pn = polish_response(case, bridge) if case.pn is not None else None
    dead_load = dead_load_deflection(case, bridge, pn)
    gaps = coverage_gaps(case, responses, n0)
    notes.extend(gap for gap in (speed_gap(case), low_speed_gap(case, n0, [r.train for r in responses]), span_gap(case)) if gap)  # the TTBI notes name unloaded crossings
    found, step_check, hunting = None, None, ()
    if case.method == "ttbi":
        from eurocheck.ttbi.hunting import case_hunting_speeds, hunting_note
        from eurocheck.ttbi.outputs import convergence_gaps, held_deck_gaps, lift_off_gaps, ttbi_outputs

        histories, found, step_check = ttbi_outputs(case, bridge, responses, notes, governing, points)
        hunting = case_hunting_speeds(case)
        notes.extend(text for text in (hunting_note(h, case.speed_max) for h in hunting) if text)
        for more in (held_deck_gaps(case), convergence_gaps(step_check), lift_off_gaps(case, responses)):
            for name, text in more.items():
                gaps[name] = f"{gaps[name]}; {text}" if name in gaps else text
    else:
        histories = _moving_load_histories(bridge, responses, points)
    return AnalysisResult(
        case=case,
        bridge=bridge,
        n0=n0,
        n3=n3,
        frequency_limit=limit,
        damping=damping,
        trains=tuple(responses),
        lm71=lm71_response(case, bridge),
        histories=histories,
        notes=tuple(notes),
        phi_double_prime=en1991_2.phi_double_prime(case.speed_max, L_Phi, n0),
        dynamic_analysis=dynamic,
        pn=pn,
        ttbi_governing=found,
        ttbi_step_check=step_check,
        vehicle_critical_speeds=hunting,
        dead_load_deflection=dead_load[0],
        dead_load_reason=dead_load[1],
        deck_ends=deck_end_response(case, bridge),
        horizontal=horizontal_response(case, bridge),
        coverage_gaps=gaps,
    )


def _figure_6_9_structure(case: Case) -> str:
    """The structure as Figure 6.9 sorts it: "simple" (one simple span, or simple spans all of one
    length, each then the same simple structure), "continuous", or "other" (a modes file, or simple
    spans of different lengths, which this reading does not cover)."""
    if case.bridge_type == "simply_supported":
        return "simple"
    if case.bridge_type == "continuous":
        if case.continuity == "continuous":
            return "continuous"
        return "simple" if max(case.spans) - min(case.spans) < 1e-9 else "other"
    return "other"


def _torsion_notes(case: Case, bridge: BridgeModel) -> list[str]:
    """What the beam's torsion and lateral bending give, and which track the moving loads use."""
    found = []
    if bridge.first_torsional_frequency is not None:
        found.append(f"first torsional mode {bridge.first_torsional_frequency:.2f} Hz")
    if bridge.first_lateral_frequency is not None:
        found.append(f"first lateral bending mode {bridge.first_lateral_frequency:.2f} Hz")
    if not found:
        return []
    text = "beam on fork supports with " + ", ".join(found)
    if bridge.torsion is not None and len(case.tracks) > 1:
        e = bridge.torsion.loaded_track
        text += (
            f"; the moving loads run on the track at {e:+g} m from the shear centre, the farthest of the {len(case.tracks)} tracks "
            "(it excites the torsional modes most), and the deck responses are those of its centreline"
        )
    elif bridge.torsion is not None and bridge.torsion.loaded_track != 0.0:
        text += f"; the track lies {bridge.torsion.loaded_track:+g} m from the shear centre: its responses include the torsional modes"
    return [text]


def _modal_notes(case: Case) -> list[str]:
    """Where a modal bridge's first lateral frequency comes from, and which of its modes are taken
    for torsion (left out of n0 and n3)."""
    data, key = case.modal, "bridge.reduced_model" if case.reduced_model is not None else "bridge.modes_file"
    notes = []
    lateral = lateral_modes(data)
    from_file = float(data.frequencies[lateral][0]) if np.any(lateral) else None
    if case.lateral_frequency is not None and from_file is not None and case.lateral_frequency == from_file:
        j = int(data.numbers[lateral][0])
        notes.append(f"first lateral mode {from_file:.2f} Hz: mode {j} of {data.path.name} ({key}), the first whose lateral shape dominates its vertical ones")
    elif case.lateral_frequency is not None:
        why = f"it overrides the first lateral mode of {data.path.name}, {from_file:.2f} Hz" if from_file is not None else f"no mode of {data.path.name} is dominantly lateral"
        notes.append(f"first lateral frequency {case.lateral_frequency:.2f} Hz from bridge.lateral_frequency ({why})")
    torsional = torsional_modes(data) & ~lateral
    if np.any(torsional) and not np.all(vertical_bending_modes(data)):  # all: none of bending, none left out
        listed = ", ".join(f"{int(j)} ({f:.2f} Hz)" for j, f in zip(data.numbers[torsional], data.frequencies[torsional]))
        notes.append(f"modes {listed} of {data.path.name} are taken for torsion (their rails move more against each other than together): n0 and n3 come from the vertical bending modes")
    return notes


def _modal_statics_note(case: Case) -> str:
    """What the static deflections, end rotations and twist of a modal bridge leave out."""
    if case.reduced_model is None:
        return "static deflections, rotations and twist of the modal bridge come from the retained modes only (modal flexibility); higher modes would add to them"
    n = case.reduced_model.mass.shape[0]
    return (
        f"static deflections and end rotations of the reduced model come from all {n} of its modes (the static flexibility of the "
        f"Craig-Bampton model {case.reduced_model.path.name}: it leaves out only the full model's fixed-interface modes not kept); "
        "the deck twist comes from the retained modes only"
    )


def _moving_load_histories(bridge: BridgeModel, responses, points) -> dict[str, TimeHistory]:
    """Time histories of the governing runs, four times the solver's sampling (smooth curves)."""
    histories = {}
    for key, attribute in (("deck_acceleration_z", "acceleration_max"), ("deck_displacement_z", "displacement_max")):
        worst = max(responses, key=lambda r: getattr(r.sweep, attribute).max())
        values = getattr(worst.sweep, attribute)
        i, _ = np.unravel_index(np.argmax(values), values.shape)
        speed = worst.sweep.speeds[i]
        histories[key] = bridge.time_history(worst.train, speed, points, bridge.time_step_for(speed) / 4)
    return histories
