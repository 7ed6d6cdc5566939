"""The cost of a run, estimated from the resolved case before anything is solved.

`estimate(case)` counts, from the inputs alone (no eigenproblem, no time step taken), what the
analysis of `eurocheck.analysis.run` will do:

* the FE eigenproblem of a continuous girder: dense generalised eigh on n DOFs, about
  EIGEN_FLOPS_PER_N3 n^3 operations and a few n x n matrices;
* the moving-load sweep: per train and speed (and the resonance refinement), the samples of the
  solver's grid, (train length + deck length) / v / dt, with dt from the solver's own rule
  (SAMPLES_PER_PERIOD samples per period of the highest mode or forcing frequency at the highest
  speed), times the work of a sample (modes x output points);
* the TTBI sweep: per train, speed and realisation, the time steps of the coupled integration,
  (2 approach + deck + train) / v / dt with dt from `ttbi.simulate.time_step_for`'s rule,
  times the work of a step (vehicle DOFs, wheels x modes, track nodes), plus the halving check;
* the static train envelopes on the influence-line grid and the governing time histories.

`work` is an estimate of floating-point operations, `memory_bytes` of the largest arrays alive at
one time (the histories of a run: samples x points, the solver's per-run state). The budgets:
DEFAULT_WORK_BUDGET = 2e12 operations (some 8 to 25 minutes at the 1.4e9 to 4e9 operations
per second the examples reached) and DEFAULT_MEMORY_BUDGET = 6 GB (a quarter of the 24 GB
development machine; 2 GB until the 3D model, whose D5.1 example holds about 300 MB of crossing
histories and running-safety quotients at once); `enforce(case, budget)` scales both. They were chosen so
that every example runs with a margin of 20 or more (docs/cost.md lists the estimates).
"""

from __future__ import annotations

import math
import os
from dataclasses import dataclass

import numpy as np

from eurocheck.bridges import continuous
from eurocheck.bridges.build import modal_n0_n3
from eurocheck.bridges.simply_supported import SINE_PIECES_PER_HALF_WAVE, bending_stiffness_from_frequency
from eurocheck.codes import en1991_2
from eurocheck.config.loader import Case
from eurocheck.errors import InputError, Problem
from eurocheck.solver import modal_moving_load
from eurocheck.solver.static_loads import GRID_STEP

#: Budgets of one run, before `enforce`'s factor: operations and bytes.
DEFAULT_WORK_BUDGET = 2e12
DEFAULT_MEMORY_BUDGET = 6e9
#: Dense generalised symmetric eigenproblem (reduction, tridiagonalisation, vectors) [operations / n^3].
EIGEN_FLOPS_PER_N3 = 10.0
#: Operations per sample and mode of the moving-load grid (the exponential sums or the exact
#: scan), and per sample, mode and output point (superposition).
SAMPLE_FLOPS_PER_MODE = 40.0
SAMPLE_FLOPS_PER_MODE_POINT = 4.0
#: Operations per time step of the coupled integration: per vehicle DOF, per wheel and mode,
#: per track node and level.
STEP_FLOPS_PER_DOF = 30.0
STEP_FLOPS_PER_WHEEL_MODE = 20.0
STEP_FLOPS_PER_TRACK_NODE = 40.0
#: The 3D integration (eurocheck/ttbi/_kernel3d.py): operations per step and wheelset (two wheels'
#: contact points with creep and saturation, the wheelset's share of the vehicle's sparse K u and
#: C u', the bodies' channels), and its step against the vertical rule's. Calibrated on the D5.1
#: 25 m crossing by the full HSLM-A3 at 390 km/h (46 wheelsets, 31 000 steps of 0.126 ms against
#: the vertical rule's 0.157 ms, 1.2 to 1.7 s of CPU: 2.2 to 2.7 us per car and step), read at the
#: 1.4e9 to 4e9 estimated operations per second of the budgets (docs/cost.md).
STEP_FLOPS_PER_WHEELSET_3D = 3000.0
STEP_RATIO_3D = 0.8
#: The 3D step's creep-damping limit on rigid rails, 0.25 / rate with rate = WHEELSET_CREEP_RATE_3D / V
#: [m/s2] (the wheelsets' yaw and sway creep damping f/V over their inertia, crossing3d.time_step_3d):
#: 1.47e4 for HSLM-A3 (47 us at 10 km/h, 94 us at 20 km/h), 0.9e4 for seed 001's empty gondola car.
WHEELSET_CREEP_RATE_3D = 1.5e4
#: The 3D two-rail track (eurocheck/ttbi/track3d.py): rows per track node (two rails, vertical and
#: lateral, and the slab; on ballasted track the half sleepers, ballast blocks and the sleeper's
#: sway instead of the slab), and the lateral creep coefficient f22 [N] of its step's rail-damping limit
#: 0.5 m_rail / (c_lateral + f22 / V), which makes slow crossings on the track dear (7 us at 20 km/h,
#: 62 us at 200 km/h, 93 us at 390 km/h measured on the D5.1 slab track; f22 of about 1.3e7 N
#: reproduces them [assumed: the order of Kalker's f22 for 60E1 rails and 85 kN wheels]).
TRACK_ROWS_3D = 5
TRACK_ROWS_3D_BALLASTED = 9
#: Operations per node and row of the 3D track per step (its kernel added about 30 us per step to
#: the D5.1 HSLM-A3 crossing's 40-45 us over 1130 nodes: about 20 per node and row at 4e9 per second).
STEP_FLOPS_PER_TRACK_NODE_3D = 20.0
TRACK_CREEP_F22_3D = 1.3e7
#: Operations per axle event (an axle crossing a piece boundary of the shapes) and mode.
EVENT_FLOPS = 40.0
#: Peaks of a train's acceleration envelope assumed refined by the resonance refinement.
REFINED_PEAKS = 3
#: Interpolation work per axle, output point and grid position of the static train envelope.
STATIC_FLOPS = 10.0
BYTES = 8.0
#: Each train x speed run is one row of the envelope table, the JSON and the report: Python
#: objects and JSON text of about 1.8 kB and 10 us per row (measured with tracemalloc on 1e5 rows).
REPORT_BYTES_PER_RUN = 1800.0
REPORT_FLOPS_PER_RUN = 2e4


@dataclass(frozen=True)
class CostEstimate:
    """What a run will cost: operations, peak memory and where they come from."""

    work: float  # estimated floating-point operations
    memory_bytes: float  # largest arrays alive at one time [B]
    summary: str  # one line: "about 1.2e9 operations and 85 MB for 570 runs"
    runs: int  # train x speed (x realisation) runs, refinement and checks included
    samples: float  # time samples or steps over all runs
    parts: tuple[tuple[str, float, float], ...]  # (input key that drives it, operations, bytes)

    def governing(self, of: str = "work") -> str:
        """The input key of the largest part of the work (or memory)."""
        index = 1 if of == "work" else 2
        return max(self.parts, key=lambda p: p[index])[0]


def _mb(n: float) -> str:
    return f"{n / 1e6:.3g} MB" if n < 1e9 else f"{n / 1e9:.3g} GB"


def _simple_frequency(span: float, EI: float, m: float) -> float:
    """n1 = pi / (2 L^2) sqrt(EI / m) [Hz] (the closed form of bridges.simply_supported)."""
    return math.pi / (2.0 * span**2) * math.sqrt(EI / m)


@dataclass(frozen=True)
class _Dynamics:
    n_modes: int
    f_max: float  # highest retained frequency [Hz]
    f_min: float  # lowest [Hz]
    half_wave: float  # shortest half-wave of a retained shape along the deck [m]
    pieces: int  # pieces of the shapes the loads cross (events per axle)
    fe_dofs: int  # DOFs of the FE eigenproblem (0: none)


def _beam_modes(case: Case, n1: float, spans: int, fields: int) -> tuple[int, float, int]:
    """Modes kept (about `spans` x `fields` per half-wave number j), the highest frequency and
    the half-waves per span, from the simple-span law n_j = j^2 n1."""
    limit = en1991_2.acceleration_frequency_limit(n1, 9.0 * n1)
    if case.modes is not None:
        j = max(1, math.ceil(case.modes / (spans * fields)))
        return case.modes, j * j * n1, j
    j = max(1, math.floor(math.sqrt(limit / n1) + 1e-12))
    return j * spans * fields, max(j * j * n1, n1), j


def _dynamics(case: Case) -> _Dynamics:
    L = max(case.spans) if case.spans else case.span
    n_spans = max(1, len(case.spans))
    if case.bridge_type == "modal" and case.modal is not None:
        f = np.asarray(case.modal.frequencies, dtype=float)
        n0, n3 = modal_n0_n3(case.modal)  # the bridge's: vertical bending modes, not a lower lateral one
        keep = (
            case.modes
            if case.modes is not None
            else max(1, int(np.sum(f <= en1991_2.acceleration_frequency_limit(n0, n3 if n3 is not None else 0.0))))
        )
        keep = min(keep, f.size)
        return _Dynamics(keep, float(f[:keep].max()), float(f[0]), case.deck_length / max(1, keep), int(case.modal.x.size), 0)
    sections = case.sections
    fields = 1
    if sections:
        EI = max(s.bending_stiffness for s in sections)
        m = min(s.mass_per_length for s in sections)
        fields += int(any(s.torsional_stiffness is not None for s in sections)) + int(
            any(s.lateral_bending_stiffness is not None for s in sections)
        )
    else:
        m = case.mass_per_length
        EI = (
            case.bending_stiffness
            if case.bending_stiffness is not None
            else bending_stiffness_from_frequency(case.natural_frequency, L, m)
        )
    n1 = _simple_frequency(L, EI, m)
    n_modes, f_max, j = _beam_modes(case, n1, n_spans, fields)
    if case.bridge_type == "simply_supported":  # the sines as Hermite cubics
        return _Dynamics(n_modes, f_max, n1, L / j, SINE_PIECES_PER_HALF_WAVE * j + 1, 0)
    per_span = case.elements_per_span or max(continuous.MIN_ELEMENTS_PER_SPAN, continuous.ELEMENTS_PER_HALF_WAVE * j)
    shortest = min(case.spans) if case.spans else L
    elements = sum(max(1, math.ceil(per_span * s / shortest - 1e-9)) for s in (case.spans or (L,)))
    load_pieces = min(per_span, max(continuous.MIN_LOAD_PIECES_PER_SPAN, continuous.LOAD_PIECES_PER_HALF_WAVE * j)) * n_spans
    dofs = 2 * (elements + 1) * fields if case.bridge_type == "continuous" else 0
    return _Dynamics(n_modes, f_max, n1, shortest / j, int(load_pieces) + 1, dofs)


def _train_key(case: Case, index: int) -> str:
    source = case.trains[index].source
    if source.startswith("custom train"):
        return "trains.custom"
    return "trains.files" if "file" in source else "trains.use"


def _speeds(case: Case) -> np.ndarray:
    speeds = case.speeds()
    if case.resonance_refinement and case.method != "ttbi":
        per_peak = 2 * math.floor(case.speed_step / (1.0 / 3.6)) + 1
        in_range = math.floor((case.speed_max - case.speed_min) * 3.6) + 1
        extra = min(REFINED_PEAKS * per_peak, in_range)
        if extra > 0:  # refined speeds lie within the range: count them at its mean slowness
            speeds = np.concatenate([speeds, np.full(extra, 2.0 / (1.0 / case.speed_min + 1.0 / case.speed_max))])
    return speeds


def _moving_load_parts(case: Case, dyn: _Dynamics) -> tuple[list, int, float]:
    speeds = _speeds(case)
    v_max = float(speeds.max())
    n_points = len(case.output_points)
    per_sample = dyn.n_modes * (SAMPLE_FLOPS_PER_MODE + SAMPLE_FLOPS_PER_MODE_POINT * n_points)
    f_force = v_max / (2.0 * dyn.half_wave)
    dt = 1.0 / (modal_moving_load.SAMPLES_PER_PERIOD * max(dyn.f_max, f_force))
    period = 1.0 / dyn.f_min
    parallel = min(speeds.size, os.cpu_count() or 1)
    parts, samples_total = [], 0.0
    for k, train in enumerate(case.trains):
        route = train.length + case.deck_length
        samples = (route / speeds + period) / dt + 2.0
        samples_total += float(samples.sum())
        work = float(samples.sum()) * per_sample + EVENT_FLOPS * train.axle_count * dyn.pieces * dyn.n_modes * speeds.size
        slowest = float(samples.max())
        # per run: the modal state and the sampled histories (modes and points, several arrays)
        memory = slowest * BYTES * (6 * dyn.n_modes + 3 * n_points) * parallel
        # the governing histories (displacement, acceleration) at dt / 4, taken at the slowest speed
        history = 4.0 * slowest
        work += 2 * history * per_sample
        memory = max(memory, history * BYTES * (2 * n_points + 6 * dyn.n_modes))
        parts.append((_dominant_key(case, k, speeds.size), work, memory))
    return parts, len(case.trains) * int(speeds.size), samples_total


def _dominant_key(case: Case, train_index: int, n_speeds: int) -> str:
    """Which input makes the sweep of one train long: many speeds, a slow speed, a long train."""
    train = case.trains[train_index]
    slowness = 40.0 / case.speed_min  # the EN 1991-2 6.4.6.2(1) default speed_min 40 m/s is 1
    length = (train.length + case.deck_length) / 500.0  # a long passenger train over a span
    many = n_speeds / 200.0
    worst = max(slowness, length, many)
    if worst == many:
        return "analysis.speed_step"
    if worst == slowness:
        return "analysis.speed_min"
    return _train_key(case, train_index)


def _ttbi_parts(case: Case, dyn: _Dynamics) -> tuple[list, int, float]:
    from eurocheck.ttbi.outputs import HALVING_CHECK_3D_KEYS, track_model
    from eurocheck.ttbi.simulate import crossing_time_step

    settings = case.ttbi
    speeds = case.speeds()
    model = track_model(settings.track)
    runs_per_speed = 1 if settings.irregularity in ("none", "file") else settings.realisations
    n_points = len(case.output_points)
    parts, samples_total, runs = [], 0.0, 0
    for k, vehicle in enumerate(case.vehicles):
        dt = crossing_time_step(dyn.f_max, vehicle, settings.contact == "rigid", model)
        route = 2 * settings.approach + case.deck_length + vehicle.length
        n_dofs = int(vehicle.matrices()[0].size)
        n_wheels = len(vehicle.wheels)
        track_rows, per_track_node = 3, STEP_FLOPS_PER_TRACK_NODE
        if settings.model == "3d":  # two wheels per wheelset, four rail shapes per mode, creep forces
            dt = _rigid_step_3d(dt, speeds) if model is None else _track_step_3d(dt, model, speeds)
            per_step = STEP_FLOPS_PER_WHEELSET_3D * n_wheels + STEP_FLOPS_PER_WHEEL_MODE * 4 * n_wheels * dyn.n_modes + 4 * n_points * dyn.n_modes
            track_rows = TRACK_ROWS_3D_BALLASTED if model is not None and model.ballasted else TRACK_ROWS_3D
            per_track_node = STEP_FLOPS_PER_TRACK_NODE_3D
        else:
            per_step = STEP_FLOPS_PER_DOF * n_dofs + STEP_FLOPS_PER_WHEEL_MODE * n_wheels * dyn.n_modes + 2 * n_points * dyn.n_modes
        steps = route / speeds / dt
        if model is not None:
            per_step += per_track_node * track_rows * (route + vehicle.length + 40.0) / model.spacing
        # every realisation at every speed, and the governing crossing again at half the step (3D: up
        # to one distinct governing crossing per key of ttbi.outputs.HALVING_CHECK_3D_KEYS)
        halving = 2.0 * min(len(HALVING_CHECK_3D_KEYS), speeds.size * runs_per_speed) if settings.model == "3d" else 2.0
        total = float(steps.sum()) * runs_per_speed + halving * float(steps.max())
        samples_total += total
        runs += speeds.size * runs_per_speed + int(halving // 2)  # the halving check's crossings
        stride = max(1, math.floor(1.0 / (2000.0 * float(np.max(dt)))))
        # 3D: Q and Y of two wheels per wheelset, their filtered copies and the running-safety
        # quotients (about 12 rows per wheel), the offsets, four deck channels per point
        channels = 4 * n_wheels + 3 * n_points + 4 if settings.model != "3d" else 12 * 2 * n_wheels + n_wheels + 4 * n_points + 8
        stored = 2 * float(steps.max()) / stride * BYTES * channels
        profile = (route + vehicle.length) / 0.05 * BYTES * 4 * runs_per_speed
        slow, long_run, many = 40.0 / case.speed_min, settings.approach / 500.0, speeds.size * runs_per_speed / 100.0
        key = (
            "analysis.speed_min"
            if slow >= max(long_run, many)
            else "ttbi.approach"
            if long_run >= many
            else ("ttbi.realisations" if runs_per_speed > 10 else "analysis.speed_step")
        )
        parts.append((key, total * per_step, stored + profile))
    return parts, runs, samples_total


def _rigid_step_3d(dt: float, speeds: np.ndarray) -> np.ndarray:
    """The 3D step on rigid rails per speed [s]: STEP_RATIO_3D x the vertical rule's, and the
    wheelsets' creep-damping limit (WHEELSET_CREEP_RATE_3D)."""
    return np.minimum(dt * STEP_RATIO_3D, 0.25 * speeds / WHEELSET_CREEP_RATE_3D)


def _track_step_3d(dt: float, model, speeds: np.ndarray) -> np.ndarray:
    """The 3D two-rail track's step per speed [s]: the vertical rule's (the track's stability limit,
    the same per rail as for the whole track) and the rail's lateral damping limit (TRACK_CREEP_F22_3D)."""
    rail_node = 0.5 * model.rail_mass * model.spacing
    rate = (0.5 * model.lateral_c1 + TRACK_CREEP_F22_3D / speeds) / rail_node
    return np.minimum(dt, 0.5 / rate)


def _static_parts(case: Case) -> list:
    n_points = len(case.output_points)
    parts = []
    for k, train in enumerate(case.trains):
        head = (train.length + case.deck_length) / GRID_STEP + 1
        # modal and exact envelopes, each axle interpolated over every head position
        parts.append((_train_key(case, k), 2 * STATIC_FLOPS * train.axle_count * n_points * head, 2 * BYTES * n_points * head))
    return parts


def estimate(case: Case) -> CostEstimate:
    """The work and memory of `eurocheck.analysis.run(case)`, from the inputs alone."""
    dyn = _dynamics(case)
    parts = []
    if dyn.fe_dofs:
        n = float(dyn.fe_dofs)
        parts.append(("bridge.elements_per_span", EIGEN_FLOPS_PER_N3 * n**3 * 3, 6 * BYTES * n * n))
    if case.method == "ttbi":
        dynamic, runs, samples = _ttbi_parts(case, dyn)
    else:
        dynamic, runs, samples = _moving_load_parts(case, dyn)
    parts += dynamic + _static_parts(case)
    parts.append(("analysis.speed_step", REPORT_FLOPS_PER_RUN * runs, REPORT_BYTES_PER_RUN * runs))
    work = float(sum(p[1] for p in parts))
    memory = float(max(p[2] for p in parts))
    summary = f"about {work:.2g} operations and {_mb(memory)} for {runs} runs"
    return CostEstimate(work, memory, summary, runs, samples, tuple(parts))


def enforce(case: Case, budget: float = 1.0) -> CostEstimate:
    """The estimate of `case`; InputError naming the key to change when the work exceeds
    DEFAULT_WORK_BUDGET x budget or the memory DEFAULT_MEMORY_BUDGET x budget."""
    found = estimate(case)
    work_limit, memory_limit = DEFAULT_WORK_BUDGET * budget, DEFAULT_MEMORY_BUDGET * budget
    if found.work > work_limit:
        expected = f"a run within the work budget of {work_limit:.2g} operations (raise it with --budget)"
        raise InputError([Problem(str(case.path), found.governing("work"), expected, found.summary)])
    if found.memory_bytes > memory_limit:
        expected = f"a run within the memory budget of {_mb(memory_limit)} (raise it with --budget)"
        raise InputError([Problem(str(case.path), found.governing("memory"), expected, found.summary)])
    return found
