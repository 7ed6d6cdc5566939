"""A vehicle train over a range of speeds and irregularity realisations: envelopes of the
coupled responses, in the same form as the moving-load sweep plus the wheel and carbody maxima."""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass

import numpy as np

from eurocheck.bridges.modal import ModalBridge
from eurocheck.solver.moving_load import SweepResult, TimeHistory
from eurocheck.ttbi.irregularity import PROFILE_CLASSES, band_sigma, file_sigma, level_profile, level_sigma_target, placed_measured
from eurocheck.ttbi.processing import CrossingMaxima, first_contact_loss, low_pass, maxima
from eurocheck.ttbi.safety_envelope import SafetyEnvelope, SafetyEnvelopeBuilder, crossing_values
from eurocheck.ttbi.simulate import CrossingResult, Profile, crossing, faded_profile
from eurocheck.ttbi.track import TrackModel
from eurocheck.ttbi.vehicles import VehicleTrain

#: Spacing of the irregularity samples [m] (the shortest wavelength of the classes is 1.5 m).
PROFILE_STEP = 0.05


@dataclass(frozen=True)
class TTBIEnvelope:
    """Per speed, the maxima over the realisations, and the realisation that gave each."""

    wheel_unloading: np.ndarray  # [-]
    unloading_realisation: np.ndarray
    carbody_acceleration: np.ndarray  # [m/s2]
    carbody_realisation: np.ndarray
    acceleration_realisation: np.ndarray  # of the deck acceleration maximum
    min_wheel_force: np.ndarray  # [N]
    lift_off: np.ndarray  # any wheel off the rail on the deck at that speed (any realisation)
    lift_off_elsewhere: np.ndarray  # ... on the approach track
    first_lift_off: tuple | None  # (speed [m/s], seed or None, wheel, position [m], time [s]) of the first found
    time_step: float
    profile_sigma_d1: tuple[float, ...]  # measured per realisation [m]
    profile_sigma_target: float | None  # from the PSD [m]
    seeds: tuple[int, ...]
    #: (speed [m/s], seed or None, why) of every crossing that did not load the deck; its maxima
    #: are left out of the envelopes
    unloaded: tuple[tuple[float, int | None, str], ...] = ()
    realisations_per_speed: int = 1
    unloaded_count: np.ndarray | None = None  # per speed, crossings that did not load the deck
    #: the 3D model's running-safety and lateral maxima (None: vertical-plane crossings)
    running_safety: SafetyEnvelope | None = None
    #: the 3D model's per-rail realisations: (seed, component, measured, target) of every component [m]
    profile_components: tuple = ()
    #: every crossing's own maxima, speed by speed, realisation by realisation (CrossingSummary)
    crossings: tuple = ()

    @property
    def loaded(self) -> np.ndarray:
        """Per speed: at least one realisation loaded the deck (the maxima there are responses)."""
        if self.unloaded_count is None:
            return np.ones(self.wheel_unloading.size, dtype=bool)
        return self.unloaded_count < self.realisations_per_speed


@dataclass(frozen=True)
class CrossingSummary:
    """The maxima of one crossing (one speed and one realisation) that the envelopes take, NaN
    where the crossing did not load the deck (one whose wheels all lifted off over the deck has
    unloading 1, as in the envelope)."""

    speed: float  # [m/s]
    realisation: int  # index within the speed
    seed: int | None  # of the random profile (None: no random profile)
    deck_loaded: bool
    deck_acceleration: float  # largest over the output points [m/s2]
    deck_displacement: float  # [m]
    wheel_unloading: float  # [-]
    carbody_acceleration: float  # [m/s2]
    min_wheel_force: float  # [N]
    lift_off: bool  # a wheel off the rail over the deck
    lift_off_elsewhere: bool  # ... on the approach track
    #: the 3D model: each quantity of eurocheck.ttbi.safety_envelope.QUANTITIES (empty: vertical plane, or not loaded)
    running_safety: dict = dataclasses.field(default_factory=dict)


#: why a crossing did not load the deck when its wheels lost contact there: a running-safety
#: failure (unloading 1 - Q/Q0 = 1), kept in the unloading envelope and the lift-off flags
LIFTED_OFF = "every wheel was off the rail (contact force zero) while over the deck"


def unloaded_deck(result: CrossingResult, deck_length: float, held: bool = False) -> str:
    """Why a crossing did not load the deck, "" where it did: no wheel over the deck in the
    simulated time, every wheel off the rail while over it, or a deck response that is zero or
    not finite at every output point (not asked of a deck `held` rigid: ttbi.bridge = "rigid")."""
    positions = result.x_front0 + result.speed * result.time[None, :] - result.wheel_offsets[:, None]
    over = (positions >= 0.0) & (positions <= deck_length)
    if not over.any():
        return "no wheel reached the deck in the simulated time"
    if not np.any(result.wheel_forces[over] > 0.0):
        return LIFTED_OFF
    if not (np.all(np.isfinite(result.deck_acceleration)) and np.all(np.isfinite(result.deck_displacement))):
        return "the deck response is not a finite number"
    if not held and not np.any(result.deck_acceleration != 0.0):
        return "the deck acceleration is zero at every output point throughout the crossing"
    return ""


@dataclass(frozen=True)
class TTBISweep:
    sweep: SweepResult
    envelope: TTBIEnvelope
    governing: dict  # "deck_acceleration" / "wheel_unloading" (/ GOVERNED_SAFETY, 3D): (speed, realisation, CrossingResult, Profile)


def profiles(irregularity: str, realisations: int, seed: int, start: float, end: float, measured=None) -> tuple[list[Profile | None], list[float], float | None]:
    """The realisations of the chosen class on [start, end] (faded in), their D1 sigmas and the
    target; [None] for level track; for 'file' the measured profile (x, r) placed by its x, zero
    outside it and tapered at its ends (`placed_measured`, as the 3D model places its rails), with
    its sigma over the file (none under 75 m)."""
    if irregularity == "none":
        return [None], [], None
    if irregularity == "file":
        x = np.arange(start, end + PROFILE_STEP, PROFILE_STEP)
        sigma = file_sigma(*measured)
        return [faded_profile(x, placed_measured(x, *measured))], [sigma] if np.isfinite(sigma) else [], None
    cls = PROFILE_CLASSES[irregularity]
    x = np.arange(start, end + PROFILE_STEP, PROFILE_STEP)
    out, sigmas = [], []
    for k in range(realisations):
        r = level_profile(cls, x, seed + k)  # scaled to the class's D1 target where it has one
        sigmas.append(band_sigma(x, r))
        out.append(faded_profile(x, r))
    return out, sigmas, level_sigma_target(cls)


@dataclass(frozen=True)
class CrossingSetup:
    """What every crossing of one vehicle train shares: the bridge (its modes only), the output
    points [m], the approach length [m], the contact and the track."""

    bridge: ModalBridge
    vehicle: VehicleTrain
    points: np.ndarray
    approach: float
    rigid: bool
    track: TrackModel | None = None


@dataclass(frozen=True)
class CrossingOutcome:
    """One crossing and what the envelopes take from it; `unloaded` says why it did not load
    the deck ("" where it did), and then the maxima are None."""

    result: CrossingResult
    unloaded: str
    maxima: CrossingMaxima | None
    acceleration_time: np.ndarray | None  # time of each output point's |acceleration| maximum [s]
    displacement_time: np.ndarray | None  # ... of its |displacement| maximum [s]


def crossing_setup(bridge: ModalBridge, vehicle: VehicleTrain, points: np.ndarray, approach: float, rigid: bool, track: TrackModel | None = None) -> CrossingSetup:
    """The setup of a train's crossings; the bridge keeps its modes and drops its static
    callables (the crossings do not use them, and they would not travel to a worker process)."""
    modes_only = dataclasses.replace(bridge, static_flexibility=None, end_rotation=None)
    return CrossingSetup(modes_only, vehicle, np.atleast_1d(np.asarray(points, dtype=float)), float(approach), bool(rigid), track)


def crossing_outcome(setup: CrossingSetup, speed: float, profile: Profile | None) -> CrossingOutcome:
    """One crossing at `speed` [m/s] over `profile` and its maxima: a pure function of its
    arguments, so that it gives the same numbers in any process."""
    result = crossing(setup.bridge, setup.vehicle, float(speed), setup.points, profile, setup.approach, setup.rigid, track=setup.track)
    why = unloaded_deck(result, setup.bridge.deck_length, held=not np.any(setup.bridge.shapes.coefficients))
    if why:  # no response of the deck to take maxima from
        return CrossingOutcome(result, why, None, None, None)
    found = maxima(result, setup.bridge.deck_length)
    acceleration_time = result.time[np.argmax(np.abs(result.deck_acceleration), axis=1)]
    displacement_time = result.time[np.argmax(np.abs(result.deck_displacement), axis=1)]
    return CrossingOutcome(result, "", found, acceleration_time, displacement_time)


def sweep_profiles(bridge: ModalBridge, vehicle: VehicleTrain, irregularity: str, realisations: int, seed: int, approach: float, measured=None):
    """The profiles of a train's crossings (`profiles` over the route of its first wheel)."""
    # the profile starts where the first wheel stands at t = 0 (every wheel behind it stands on
    # level track there, in static equilibrium) and fades in over FADE_IN metres
    start = -approach
    end = bridge.deck_length + approach + vehicle.length + 1.0  # the first wheel travels this far
    return profiles(irregularity, realisations, seed, start, end, measured)


def ttbi_sweep(
    bridge: ModalBridge,
    vehicle: VehicleTrain,
    speeds: np.ndarray,
    points: np.ndarray,
    irregularity: str,
    realisations: int,
    seed: int,
    approach: float,
    rigid: bool,
    measured=None,
    track: TrackModel | None = None,
) -> TTBISweep:
    """Every speed with every realisation, one after the other (see `ttbi_envelope`)."""
    setup = crossing_setup(bridge, vehicle, points, approach, rigid, track)
    runs, sigmas, target = sweep_profiles(bridge, vehicle, irregularity, realisations, seed, approach, measured)
    outcomes = (crossing_outcome(setup, float(v), profile) for v in speeds for profile in runs)
    return ttbi_envelope(vehicle.name, setup.points, speeds, runs, sigmas, target, irregularity, seed, outcomes)


def ttbi_envelope(name: str, points: np.ndarray, speeds: np.ndarray, runs: list, sigmas: list[float], target: float | None, irregularity: str, seed: int, outcomes) -> TTBISweep:
    """The envelopes of a train's crossings, `outcomes` in the order speed by speed, the
    realisations (`runs`) within each speed; where two give the same maximum, the first counts."""
    found = _Envelopes.empty(speeds.size, points.size)
    outcomes = iter(outcomes)
    for i, v in enumerate(speeds):
        for k, profile in enumerate(runs):
            outcome: CrossingOutcome = next(outcomes)
            run_seed = seed + k if irregularity in PROFILE_CLASSES else None
            found.time_step = outcome.result.time_step
            if outcome.unloaded:
                found.take_unloaded(i, float(v), k, run_seed, outcome, profile)
            else:
                found.take_loaded(i, float(v), k, run_seed, outcome, profile)
    seeds = tuple(seed + k for k in range(len(runs))) if irregularity in PROFILE_CLASSES else ()
    swept = found.assemble(name, points, speeds, len(runs), sigmas, target, seeds)
    components = tuple(row for run in runs if hasattr(run, "sigmas") for row in ((run.seed, c.component, c.measured, c.target) for c in run.sigmas))
    if not components:
        return swept
    return dataclasses.replace(swept, envelope=dataclasses.replace(swept.envelope, profile_components=components))


#: The 3D running-safety maxima (fields of running_safety.RunningSafety) whose governing crossing is
#: kept besides the deck acceleration's and the unloading's: the step-halving check runs each
#: distinct one again (ttbi.outputs.HALVING_CHECK_3D_KEYS).
GOVERNED_SAFETY = ("nadal", "guiding_force_sum", "instability_rms", "overturning", "derailment")


@dataclass
class _Envelopes:
    """The envelopes while the crossings come in: per speed i (and output point), the maxima so
    far and the realisation k that gave each; `best` holds the governing crossing of each kind."""

    dmax: np.ndarray
    amax: np.ndarray
    dtime: np.ndarray
    atime: np.ndarray
    unloading: np.ndarray
    unloading_k: np.ndarray
    carbody: np.ndarray
    carbody_k: np.ndarray
    acc_k: np.ndarray
    min_force: np.ndarray
    lift: np.ndarray
    lift_elsewhere: np.ndarray
    unloaded_count: np.ndarray
    unloaded: list = dataclasses.field(default_factory=list)
    crossings: list = dataclasses.field(default_factory=list)  # CrossingSummary, in the order they came
    first_lift: tuple | None = None
    time_step: float | None = None
    safety: SafetyEnvelopeBuilder | None = None  # created by the first 3D crossing
    best: dict = dataclasses.field(default_factory=lambda: {"deck_acceleration": (-np.inf, None), "wheel_unloading": (-np.inf, None)})

    @classmethod
    def empty(cls, n_s: int, n_p: int) -> _Envelopes:
        """No crossing yet, for n_s speeds and n_p output points."""
        return cls(
            np.zeros((n_s, n_p)), np.zeros((n_s, n_p)), np.zeros((n_s, n_p)), np.zeros((n_s, n_p)),
            np.full(n_s, -np.inf), np.zeros(n_s, dtype=int), np.zeros(n_s), np.zeros(n_s, dtype=int), np.zeros(n_s, dtype=int),
            np.full(n_s, np.inf), np.zeros(n_s, dtype=bool), np.zeros(n_s, dtype=bool), np.zeros(n_s, dtype=int),
        )  # fmt: skip

    def take_unloaded(self, i: int, v: float, k: int, run_seed: int | None, outcome: CrossingOutcome, profile) -> None:
        """A crossing that did not load the deck: listed, its maxima left out; one whose wheels
        all lifted off over the deck counts as full unloading (1 - Q/Q0 = 1)."""
        self.unloaded.append((v, run_seed, outcome.unloaded))
        self.unloaded_count[i] += 1
        lifted = outcome.unloaded == LIFTED_OFF
        nan = float("nan")
        self.crossings.append(CrossingSummary(v, k, run_seed, False, nan, nan, 1.0 if lifted else nan, nan, 0.0 if lifted else nan, lifted, False))
        if lifted:
            self._take_lift_off_over_deck(i, v, k, run_seed, outcome.result, profile)

    def _take_lift_off_over_deck(self, i: int, v: float, k: int, run_seed: int | None, result: CrossingResult, profile) -> None:
        self.lift[i], self.min_force[i] = True, 0.0
        if 1.0 > self.unloading[i]:
            self.unloading[i], self.unloading_k[i] = 1.0, k
        self._take_best("wheel_unloading", 1.0, (v, k, result, profile))
        if self.first_lift is None:
            self.first_lift = (v, run_seed, *_first_loss_of_contact(result))

    def take_loaded(self, i: int, v: float, k: int, run_seed: int | None, outcome: CrossingOutcome, profile) -> None:
        """A crossing that loaded the deck: its maxima enter the envelopes of speed i."""
        m: CrossingMaxima = outcome.maxima
        self._take_deck(i, k, m, outcome)
        self._take_vehicle(i, k, m)
        safety = {q: value for q, (value, _) in crossing_values(m).items()} if hasattr(m, "safety") else {}
        self.crossings.append(CrossingSummary(
            v, k, run_seed, True, float(m.deck_acceleration.max()), float(m.deck_displacement.max()), float(m.wheel_unloading),
            float(m.carbody_acceleration), float(m.min_wheel_force), bool(m.lift_off), bool(m.lift_off_elsewhere), safety,
        ))  # fmt: skip
        if self.first_lift is None and m.first_lift_off is not None:
            self.first_lift = (v, run_seed, *m.first_lift_off)
        governing = (v, k, outcome.result, profile)
        if hasattr(m, "safety"):  # a 3D crossing (eurocheck.ttbi.outcome3d.Crossing3DMaxima)
            if self.safety is None:
                self.safety = SafetyEnvelopeBuilder(self.unloading.size)
            self.safety.take(i, k, m)
            for quantity in GOVERNED_SAFETY:
                self.best.setdefault(quantity, (-np.inf, None))
                self._take_best(quantity, getattr(m.safety, quantity).value, governing)  # NaN (a lifted wheel) never governs
        self._take_best("deck_acceleration", float(m.deck_acceleration.max()), governing)
        self._take_best("wheel_unloading", m.wheel_unloading, governing)

    def _take_deck(self, i: int, k: int, m: CrossingMaxima, outcome: CrossingOutcome) -> None:
        """Per output point, the larger deck acceleration and displacement and their times."""
        better = m.deck_acceleration > self.amax[i]
        self.amax[i] = np.where(better, m.deck_acceleration, self.amax[i])
        self.atime[i] = np.where(better, outcome.acceleration_time, self.atime[i])
        if better.any() and m.deck_acceleration.max() >= self.amax[i].max():
            self.acc_k[i] = k
        worse_d = m.deck_displacement > self.dmax[i]
        self.dmax[i] = np.where(worse_d, m.deck_displacement, self.dmax[i])
        self.dtime[i] = np.where(worse_d, outcome.displacement_time, self.dtime[i])

    def _take_vehicle(self, i: int, k: int, m: CrossingMaxima) -> None:
        """The wheel unloading, carbody acceleration, least wheel force and lift-off flags."""
        if m.wheel_unloading > self.unloading[i]:
            self.unloading[i], self.unloading_k[i] = m.wheel_unloading, k
        if m.carbody_acceleration > self.carbody[i]:
            self.carbody[i], self.carbody_k[i] = m.carbody_acceleration, k
        self.min_force[i] = min(self.min_force[i], m.min_wheel_force)
        self.lift[i] |= m.lift_off
        self.lift_elsewhere[i] |= m.lift_off_elsewhere

    def _take_best(self, key: str, value: float, governing: tuple) -> None:
        # strictly larger: of two equal maxima the first crossing governs
        if value > self.best[key][0]:
            self.best[key] = (value, governing)

    def assemble(self, name: str, points: np.ndarray, speeds: np.ndarray, realisations: int, sigmas: list[float], target: float | None, seeds: tuple[int, ...]) -> TTBISweep:
        """The sweep result, the TTBI envelope and the governing crossings."""
        dt = float(self.time_step)
        n_s = speeds.size
        sweep = SweepResult(name, np.asarray(speeds, dtype=float), points, self.dmax, self.dtime, self.amax, self.atime, np.ones(n_s, dtype=bool), dt)
        envelope = TTBIEnvelope(
            self.unloading, self.unloading_k, self.carbody, self.carbody_k, self.acc_k, self.min_force, self.lift, self.lift_elsewhere,
            self.first_lift, dt, tuple(sigmas), target, seeds, tuple(self.unloaded), realisations, self.unloaded_count,
            None if self.safety is None else self.safety.assemble(), crossings=tuple(self.crossings),
        )  # fmt: skip
        return TTBISweep(sweep, envelope, {key: value[1] for key, value in self.best.items() if value[1] is not None})


def _first_loss_of_contact(result: CrossingResult) -> tuple[int, float, float]:
    """(wheel, position [m], time [s]) where a wheel first lost contact in the crossing."""
    positions = result.x_front0 + result.speed * result.time[None, :] - result.wheel_offsets[:, None]
    return first_contact_loss(result, positions)


def history_of(name: str, crossing_result: CrossingResult, deck_length: float, points: np.ndarray) -> TimeHistory:
    """The deck responses of a crossing as a TimeHistory (time from the first wheel reaching the deck)."""
    t0 = -crossing_result.x_front0 / crossing_result.speed
    last_exit = (deck_length + crossing_result.wheel_offsets.max()) / crossing_result.speed
    return TimeHistory(name, crossing_result.speed, points, crossing_result.time - t0, crossing_result.deck_displacement.T, crossing_result.deck_acceleration.T, last_exit)


def filtered_wheel_force(crossing_result: CrossingResult, wheel: int) -> np.ndarray:
    dt = float(crossing_result.time[1] - crossing_result.time[0])
    return low_pass(crossing_result.wheel_forces[wheel], dt)
