"""Moving constant axle loads on a simply supported beam, by exact modal superposition.

For mode j of a simply supported beam (shape sin(j pi x / L)) an axle P entering at t_k
forces the modal equation with P sin(Omega_j (t - t_k)) / M_j, Omega_j = j pi v / L, until it
leaves at t_k + L / v. Every axle on the bridge therefore forces a mode at the same frequency,
and the modal response is an exact sum of two families of complex exponentials:

    q_j(t) = Re[ w_p(t) + w_h(t) ],
    w_p(t) = sum over events e with t_e <= t of  g_e C_j  exp(i Omega_j (t - t_e)),
    w_h(t) = sum over events e with t_e <= t of  g_e B_j  exp(lambda_j (t - t_e)),

where events are axle entries (g = P) and exits (g = -(-1)^j P), C_j is the steady-state
amplitude, B_j the free-vibration amplitude that starts each axle from rest (and keeps the
state continuous when it leaves), and lambda_j = -zeta omega + i omega_d. Between events each
sum is a constant times one exponential, so it is computed per event and spread over a uniform
time grid: the sampled responses are exact, without a time-stepping error. The maxima between
samples are then found exactly: Newton's method on the closed form's derivative from every
sampled peak that can hold the maximum, and the closed form at every axle event, where the
response has a kink.

The free vibration after the last axle leaves is followed until the remaining modal amplitudes
can no longer reach the maximum already found.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from eurocheck.bridges.simply_supported import SimplySupportedBeam
from eurocheck.trains.axles import AxleTrain

#: Samples per period of the highest frequency present (mode or forcing).
SAMPLES_PER_PERIOD = 8
#: Sampled peaks within this fraction of the sampled maximum are refined exactly. A sinusoid
#: sampled SAMPLES_PER_PERIOD times per period loses at most 1 - cos(pi / 8) = 7.6 % at its
#: crest; twice that keeps every interval that can hold the true maximum.
CANDIDATE_MARGIN = 0.15
#: Newton steps on the exact derivative when refining a sampled peak.
NEWTON_STEPS = 4
#: Longest free vibration followed after the last axle, in fundamental periods.
MAX_FREE_VIBRATION_PERIODS = 50
#: Speeds processed together on one time grid, and the most samples such a group may hold.
SPEED_BLOCK = 64
BLOCK_SAMPLES = 1_500_000
#: Speeds whose grid values are formed together (small enough for the arrays to stay in cache).
CHUNK_ROWS = 8
#: Largest growth exp(|Re(rate)| t) inside one segment of an exponential scan: sums of
#: deposits referred to a segment start then lose at most exp(5) * eps of precision.
_SEGMENT_GROWTH = 5.0


class MovingLoadError(RuntimeError):
    """The moving-load solution could not be completed."""


@dataclass(frozen=True)
class SweepResult:
    """Maxima of one train over a range of speeds. Arrays are (n_speeds, n_points).

    Displacements are positive downwards [m]; accelerations [m/s2]; times from the entry of
    the first axle [s]. `free_vibration_complete` is False where the free vibration was cut
    after MAX_FREE_VIBRATION_PERIODS while its amplitude could still exceed the maximum found
    (only possible with almost no damping).
    """

    train: str
    speeds: np.ndarray
    points: np.ndarray
    displacement_max: np.ndarray
    displacement_time: np.ndarray
    acceleration_max: np.ndarray
    acceleration_time: np.ndarray
    free_vibration_complete: np.ndarray
    time_step: float


@dataclass(frozen=True)
class TimeHistory:
    """Response of one train at one speed: arrays (n_times, n_points)."""

    train: str
    speed: float
    points: np.ndarray
    time: np.ndarray
    displacement: np.ndarray
    acceleration: np.ndarray
    last_axle_exit: float


@dataclass(frozen=True)
class _ModeConstants:
    """Per-mode constants; speed-dependent ones are (n_speeds, n_modes)."""

    omega_force: np.ndarray  # Omega_j = j pi v / L [rad/s]
    forced_amplitude: np.ndarray  # C_j [m/N]
    free_amplitude: np.ndarray  # B_j [m/N]
    pole: np.ndarray  # lambda_j, shape (n_modes,)
    exit_sign: np.ndarray  # -(-1)^j, shape (n_modes,)


def _mode_constants(beam: SimplySupportedBeam, speeds: np.ndarray) -> _ModeConstants:
    j = beam.mode_numbers.astype(float)
    omega = beam.angular_frequencies.copy()
    zeta = beam.damping_ratios
    if np.any(zeta >= 1.0):
        raise MovingLoadError("damping ratio must be below 1 (critical damping) for every mode")
    M = beam.modal_masses
    Omega = np.outer(speeds, j * np.pi / beam.span)
    denominator = omega**2 - Omega**2 + 2j * zeta * omega * Omega
    # Undamped exact resonance of a single crossing has a finite limit; detuning the frequency
    # by 1e-7 reaches it without the 0/0 of the closed form.
    exact = np.abs(denominator) < 1e-7 * omega**2
    if np.any(exact):
        denominator = np.where(exact, (omega * (1 + 1e-7)) ** 2 - Omega**2, denominator)
    C = -1j / (M * denominator)
    pole = -zeta * omega + 1j * omega * np.sqrt(1.0 - zeta**2)
    # Free vibration that cancels the forced state (C, i Omega C) when an axle enters.
    dq = -C.real
    dv = -(1j * Omega * C).real
    B = dq + 1j * (pole.real * dq - dv) / pole.imag
    return _ModeConstants(
        omega_force=Omega,
        forced_amplitude=C,
        free_amplitude=B,
        pole=pole,
        exit_sign=-((-1.0) ** j),
    )


def time_step_for(beam: SimplySupportedBeam, max_speed: float) -> float:
    """Grid step resolving the highest modal or forcing frequency SAMPLES_PER_PERIOD times [s]."""
    f_modes = float(beam.frequencies.max())
    f_force = float(beam.mode_numbers.max()) * max_speed / (2.0 * beam.span)
    return 1.0 / (SAMPLES_PER_PERIOD * max(f_modes, f_force))


def _events(train: AxleTrain, span: float, exit_sign: np.ndarray):
    """Entry and exit positions of the axles, sorted [m], and weights g (n_modes, n_events) [N].

    An event at position s happens at time s / v, so one ordering serves every speed.
    """
    positions = np.concatenate([train.offsets, train.offsets + span])
    weights = np.concatenate(
        [np.broadcast_to(train.loads, (exit_sign.size, train.axle_count)), exit_sign[:, None] * train.loads], axis=1
    )
    order = np.argsort(positions, kind="stable")
    return positions[order], weights[:, order]


def _active_modes(beam: SimplySupportedBeam, points: np.ndarray) -> np.ndarray:
    """Modes that move at least one output point (e.g. even modes vanish at midspan)."""
    return np.any(np.abs(beam.shapes(points)) > 1e-9, axis=0)


@dataclass(frozen=True)
class _Steps:
    """w[r, n] = values[r, k] exp(rate[r] (n dt - T_s)) for at[r, k] <= n < at[r, k + 1].

    T_s = s seg_len dt is the start of the segment s = n // seg_len that holds sample n; the
    breakpoints `at` are the segment starts and the samples that follow each event.
    """

    rate: np.ndarray  # (n_rows,) complex [1/s]
    at: np.ndarray  # (n_rows, n_breaks) sample indices, ascending
    values: np.ndarray  # (n_rows, n_breaks) complex
    seg_len: int
    n_seg: int
    dt: float

    def counts(self) -> np.ndarray:
        end = np.full((self.at.shape[0], 1), self.n_seg * self.seg_len)
        return np.diff(np.concatenate([self.at, end], axis=1), axis=1)

    def local(self, factor: complex | np.ndarray = 1.0) -> np.ndarray:
        """factor * exp(rate (n dt - T_s)) over one segment: (n_rows or 1, 1, seg_len)."""
        uniform = bool(np.all(self.rate == self.rate[0]))
        rate = self.rate[:1] if uniform else self.rate
        return (np.asarray(factor)[..., None] * np.exp(np.outer(rate, self.dt * np.arange(self.seg_len))))[:, None, :]

    def state(self, rows: np.ndarray, samples: np.ndarray) -> np.ndarray:
        """w at (rows, samples), complex."""
        n_breaks = self.at.shape[1]
        span = self.n_seg * self.seg_len
        flat_at = (self.at + span * np.arange(self.at.shape[0])[:, None]).ravel()
        k = np.searchsorted(flat_at, samples + span * rows, side="right") - 1
        since = (samples - (samples // self.seg_len) * self.seg_len) * self.dt
        return self.values.ravel()[k] * np.exp(self.rate[rows] * since) if n_breaks else np.zeros(samples.size, complex)


def segment_length(rates: np.ndarray, dt: float, n_samples: int) -> int:
    """Samples per segment: exp(rate t) within a segment stays within exp(+-_SEGMENT_GROWTH)."""
    decay = float(np.abs(np.asarray(rates).real).max()) * dt
    seg_len = 256 if decay == 0.0 else int(max(64, min(256, _SEGMENT_GROWTH / decay)))  # 256: small tables
    return min(seg_len, n_samples)


def _exponential_sums(rate, event_times, amplitudes, dt, n_samples, seg_len) -> _Steps:
    """w[r, n] = sum over events with t_e <= n dt of A[r, e] exp(rate[r] (n dt - t_e)), as steps.

    Between two events (or segment starts) the sum referred to the start of its segment is
    constant, so it is computed once per event from small arrays; the samples then only need the
    factor exp(rate (t_n - T_segment)). Segments keep that factor and the referred deposits
    within exp(+-_SEGMENT_GROWTH), and the carry from segment to segment is exact.

    Args:
        rate: (n_rows,) complex rates [1/s], Re(rate) <= 0.
        event_times: (n_rows, n_events) [s], ascending along each row.
        amplitudes: (n_rows, n_events) complex.
        dt: grid step [s]; n_samples: grid length; seg_len: from `segment_length`.
    """
    n_rows = event_times.shape[0]
    n_seg = -(-n_samples // seg_len)
    sample = np.ceil(event_times / dt - 1e-9).astype(np.int64)
    segment = sample // seg_len
    deposits = amplitudes * np.exp(-rate[:, None] * (event_times - segment * (seg_len * dt)))
    flat = (np.arange(n_rows)[:, None] * n_seg + segment).ravel()
    totals = (
        np.bincount(flat, weights=deposits.real.ravel(), minlength=n_rows * n_seg)
        + 1j * np.bincount(flat, weights=deposits.imag.ravel(), minlength=n_rows * n_seg)
    ).reshape(n_rows, n_seg)
    # carry into segment s = sum over s' < s of exp(rate (s - s') seg_len dt) totals[s']
    lag = np.arange(n_seg)[:, None] - np.arange(n_seg)[None, :]
    powers = np.exp(np.outer(rate, seg_len * dt * np.arange(n_seg)))  # (n_rows, n_seg)
    transfer = np.where(lag > 0, powers[:, np.clip(lag, 0, None)], 0.0)  # (n_rows, n_seg, n_seg)
    carry = np.einsum("rst,rt->rs", transfer, totals)
    # value after each event: its segment's carry plus the deposits of that segment so far
    before_segment = np.concatenate([np.zeros((n_rows, 1)), np.cumsum(totals, axis=1)[:, :-1]], axis=1)
    after_event = np.take_along_axis(carry - before_segment, segment, axis=1) + np.cumsum(deposits, axis=1)
    # breakpoints: segment starts (first when they share a sample with an event), then events
    starts = np.broadcast_to(np.arange(n_seg) * seg_len, (n_rows, n_seg))
    order = np.argsort(np.concatenate([2 * starts, 2 * sample + 1], axis=1), axis=1, kind="stable")
    values = np.take_along_axis(np.concatenate([carry, after_event], axis=1), order, axis=1)
    at = np.take_along_axis(np.concatenate([starts, sample], axis=1), order, axis=1)
    return _Steps(rate, at, values, seg_len, n_seg, dt)


def _block(beam, train, speeds, dt, consts, points):
    """The exponential sums (as steps) of one train at a block of speeds sharing one grid."""
    positions, weights = _events(train, beam.span, consts.exit_sign)
    times = positions[None, :] / speeds[:, None]  # (n_speeds, n_events)
    period = 1.0 / float(beam.frequencies.min())
    n_samples = int(np.ceil((times[:, -1].max() + period) / dt)) + 2
    n_rows = speeds.size
    seg_len = segment_length(consts.pole, dt, n_samples)
    forced, free = [], []
    for m in range(consts.pole.size):
        g = weights[m][None, :]
        forced.append(_exponential_sums(1j * consts.omega_force[:, m], times, g * consts.forced_amplitude[:, m][:, None], dt, n_samples, seg_len))
        free.append(_exponential_sums(np.full(n_rows, consts.pole[m]), times, g * consts.free_amplitude[:, m][:, None], dt, n_samples, seg_len))
    return {
        "counts": forced[0].counts(),  # breakpoints are shared by every sum of the block
        "forced_local": [f.local()[:, 0, :] for f in forced],  # (n_rows, seg_len)
        "free_local": [f.local()[0, 0, :] for f in free],  # (seg_len,)
        "n_samples": n_samples,
        "period": period,
        "seg_len": seg_len,
        "dt": dt,
        "speeds": speeds,
        "positions": positions,
        "weights": weights,
        "last_exit": times[:, -1],
        "forced": forced,
        "free": free,
        "phi": beam.shapes(points),  # (n_points, n_modes)
    }


def _grid(block, consts, rows: slice, n_samples: int):
    """Sampled displacement and acceleration of `rows` on the first `n_samples` samples of the
    block's grid, each (n_points, n_rows, n_samples)."""
    n, seg_len, phi = rows.stop - rows.start, block["seg_len"], block["phi"]
    displacement = np.zeros((phi.shape[0], n, n_samples))
    acceleration = np.zeros_like(displacement)
    padded = -(-n_samples // seg_len) * seg_len
    ends = np.minimum(np.cumsum(block["counts"][rows], axis=1), padded)
    repeat = np.diff(np.concatenate([np.zeros((n, 1), dtype=ends.dtype), ends], axis=1), axis=1).ravel()
    for m in range(consts.pole.size):
        forced, free = block["forced"][m], block["free"][m]
        F = np.repeat(forced.values[rows].ravel(), repeat).reshape(n, -1, seg_len)
        F *= block["forced_local"][m][rows][:, None, :]
        H = np.repeat(free.values[rows].ravel(), repeat).reshape(n, -1, seg_len)
        H *= block["free_local"][m]
        F = F.reshape(n, -1)[:, :n_samples]
        H = H.reshape(n, -1)[:, :n_samples]
        lam2 = consts.pole[m] ** 2
        q = F.real + H.real
        qdd = (-(consts.omega_force[rows, m] ** 2))[:, None] * F.real
        qdd += lam2.real * H.real
        qdd -= lam2.imag * H.imag
        for p in np.nonzero(phi[:, m])[0]:
            displacement[p] += phi[p, m] * q
            acceleration[p] += phi[p, m] * qdd
    return displacement, acceleration


def _sampled_candidates(block, consts):
    """Grid maxima and the places where the exact maximum may lie, chunk by chunk.

    Returns, for displacement and acceleration, the sampled maximum per (point, speed), the
    candidate peaks (point, row, sample) within CANDIDATE_MARGIN of it, and a flag per axle
    event telling whether the samples around it come within that margin. The grid of a chunk
    of CHUNK_ROWS speeds is formed, read and dropped while it is in cache.
    """
    n_rows, dt = block["speeds"].size, block["dt"]
    event_times = block["positions"][None, :] / block["speeds"][:, None]
    before = np.minimum(np.floor(event_times / dt + 1e-9).astype(np.int64), block["n_samples"] - 2)
    n_points = block["phi"].shape[0]
    peaks = [np.zeros((n_points, n_rows)) for _ in range(2)]
    candidates = [[], []]
    near_events = np.zeros(event_times.shape, dtype=bool)
    grid_end = np.zeros(n_rows, dtype=np.int64)
    for lo in range(0, n_rows, CHUNK_ROWS):
        rows = slice(lo, min(lo + CHUNK_ROWS, n_rows))
        # each chunk's own grid: one fundamental period past its slowest last axle
        n_samples = min(block["n_samples"], int(np.ceil((block["last_exit"][rows].max() + block["period"]) / dt)) + 2)
        grid_end[rows] = n_samples - 1
        for k, sampled in enumerate(_grid(block, consts, rows, n_samples)):
            np.abs(sampled, out=sampled)
            sampled[:, :, 0] = sampled[:, :, -1] = 0.0  # zero at rest; keeps neighbours in range
            peak = sampled.max(axis=2)
            peaks[k][:, rows] = peak
            threshold = (1.0 - CANDIDATE_MARGIN) * peak[:, :, None]
            p, r, n = np.nonzero(sampled >= threshold)
            value = sampled[p, r, n]
            local_max = (value >= sampled[p, r, n - 1]) & (value >= sampled[p, r, n + 1]) & (value > 0)
            candidates[k].append((p[local_max], r[local_max] + lo, n[local_max]))
            b = before[rows]
            chunk_rows = np.arange(b.shape[0])[:, None]
            high = np.maximum(sampled[:, chunk_rows, b], sampled[:, chunk_rows, b + 1])  # (n_points, n, n_events)
            near_events[rows] |= np.any(high >= threshold, axis=0)
    merged = [tuple(np.concatenate(parts) for parts in zip(*c)) for c in candidates]
    return peaks, merged, near_events, grid_end


_ORDER = {"displacement": 0, "acceleration": 2}


def _exact_at(block, consts, rows, query_times, order, count=1):
    """Exact time derivatives order ... order + count - 1 of the displacement at arbitrary times.

    Returns (count, n_points, n_query). Propagates the sampled state from the sample at or
    before each time and adds the axle events between that sample and the time; derivatives of
    the forced part carry (i Omega)^k, of the free part lambda^k.
    """
    dt = block["dt"]
    n_samples = block["n_samples"]
    base = np.clip(np.floor(query_times / dt + 1e-9).astype(np.int64), 0, n_samples - 1)
    since = query_times - base * dt
    speeds = block["speeds"][rows]
    positions = block["positions"]
    # events after the base sample's deposits (the rule of _exponential_sums: an event belongs
    # to sample ceil(t_e / dt - 1e-9)) and not after the query time, by position s = v t_e
    first = np.searchsorted(positions, (base + 1e-9) * dt * speeds, side="right")
    last = np.searchsorted(positions, query_times * speeds, side="right")
    extra = int((last - first).max(initial=0))
    result = np.zeros((count, block["phi"].shape[0], query_times.size))
    for m in range(consts.pole.size):
        Omega = consts.omega_force[rows, m]
        pole = consts.pole[m]
        forced = block["forced"][m].state(rows, base) * np.exp(1j * Omega * since)
        free = block["free"][m].state(rows, base) * np.exp(pole * since)
        for k in range(extra):
            e = np.minimum(first + k, positions.size - 1)
            present = (first + k) < last
            g = np.where(present, block["weights"][m][e], 0.0)
            age = np.where(present, query_times - positions[e] / speeds, 0.0)
            forced = forced + g * consts.forced_amplitude[rows, m] * np.exp(1j * Omega * age)
            free = free + g * consts.free_amplitude[rows, m] * np.exp(pole * age)
        k = np.arange(order, order + count)[:, None]
        value = ((1j * Omega[None, :]) ** k * forced[None, :]).real + (pole**k * free[None, :]).real  # (count, n_query)
        result += block["phi"][:, m][None, :, None] * value[:, None, :]
    return result


def _refined_maxima(block, consts):
    """Exact maxima of |displacement| and |acceleration| and their times, per (point, speed).

    Candidates are the sampled local maxima of |response| within CANDIDATE_MARGIN of the sampled
    maximum. Each is refined by Newton's method on the exact derivative of the closed form, and
    the response is also evaluated at the axle events near high samples: the next derivative
    jumps there and a maximum can sit on the kink. Both responses share the exact evaluations
    (derivatives 0 to 4 of the displacement).
    """
    dt = block["dt"]
    n_points = block["phi"].shape[0]
    event_times = block["positions"][None, :] / block["speeds"][:, None]  # (n_speeds, n_events)
    peaks, sampled_peaks, near_events, grid_end = _sampled_candidates(block, consts)
    kinds, points, rows, starts = [], [], [], []
    for kind, (p, r, n) in zip(("displacement", "acceleration"), sampled_peaks):
        t0 = n * dt
        # Newton from the sample, and from both sides of any event within the interval, whose
        # kink would stop an iteration started across it
        kth = np.searchsorted(block["positions"], (t0 - dt) * block["speeds"][r])
        near = kth < event_times.shape[1]
        t_event = np.where(near, event_times[r, np.minimum(kth, event_times.shape[1] - 1)], np.inf)
        near &= t_event <= t0 + dt
        side = 1e-9 * dt
        for chosen, start in ((slice(None), t0), (near, t_event - side), (near, t_event + side)):
            kinds.append(np.full(p[chosen].size, _ORDER[kind]))
            points.append(p[chosen])
            rows.append(r[chosen])
            starts.append(start[chosen])
    order = np.concatenate(kinds)
    point_idx = np.concatenate(points)
    row_idx = np.concatenate(rows)
    t_max = grid_end[row_idx] * dt
    t = np.clip(np.concatenate(starts), 0.0, t_max)
    lo, hi = np.clip(t - dt, 0.0, t_max), np.clip(t + dt, 0.0, t_max)
    picks = np.arange(t.size)
    best_value = np.zeros(t.size)
    best_time = t.copy()
    for step_number in range(NEWTON_STEPS + 1):
        derivatives = _exact_at(block, consts, row_idx, t, 0, 5)
        y, dy, ddy = (derivatives[order + d, point_idx, picks] for d in range(3))
        better = np.abs(y) > best_value
        best_value = np.where(better, np.abs(y), best_value)
        best_time = np.where(better, t, best_time)
        # a maximum of |y| needs y'' of the opposite sign to y
        step = np.where(y * ddy < 0, -dy / np.where(ddy != 0, ddy, 1.0), 0.0)
        step = np.clip(step, -0.5 * dt, 0.5 * dt)
        if step_number == NEWTON_STEPS or np.all(np.abs(step) < 1e-10 * dt):
            break
        t = np.clip(t + step, lo, hi)
    event_rows, event_index = np.nonzero(near_events)
    at_time = event_times[event_rows, event_index]
    at_events = _exact_at(block, consts, event_rows, at_time, 0, 3)
    results = []
    for kind_index, kind in enumerate(("displacement", "acceleration")):
        mine = order == _ORDER[kind]
        values = np.concatenate([best_value[mine], np.abs(at_events[_ORDER[kind]]).ravel()])
        times = np.concatenate([best_time[mine], np.tile(at_time, n_points)])
        p = np.concatenate([point_idx[mine], np.repeat(np.arange(n_points), event_rows.size)])
        r = np.concatenate([row_idx[mine], np.tile(event_rows, n_points)])
        maximum = peaks[kind_index].copy()
        when = np.zeros_like(maximum)
        ascending = np.argsort(values, kind="stable")
        p, r, values, times = p[ascending], r[ascending], values[ascending], times[ascending]
        maximum[p, r] = np.maximum(values, maximum[p, r])
        when[p, r] = times
        results.append((maximum, when))
    return results, grid_end


def _free_vibration_maxima(block, consts, kind, maximum, when, grid_end):
    """Follow the free vibration past the grid while its amplitude can exceed the maximum.

    After the grid every axle has left, so each mode is the pure exponential
    w_h(t_end) exp(lambda (t - t_end)); sum_j |phi_j| |lambda_j|^k |w_h,j| exp(-zeta_j omega_j s)
    bounds |response| from t_end + s on, which ends the search rigorously.
    """
    t_end = grid_end * block["dt"]  # per speed
    # sampled without refinement, so 16 times finer: a crest is missed by < 1 - cos(pi/128)
    dt = block["dt"] / 16.0
    phi = block["phi"]
    last = grid_end
    rows_all = np.arange(maximum.shape[1])
    # (n_modes, n_speeds); the forced part is ~0 once every axle has left
    state = np.array([block["free"][m].state(rows_all, last) + block["forced"][m].state(rows_all, last) for m in range(consts.pole.size)])
    weight = np.ones_like(consts.pole) if kind == "displacement" else consts.pole**2
    period = 2.0 * np.pi / np.abs(consts.pole).min()
    steps = np.arange(0, int(np.ceil(period / dt)) + 1) * dt
    maximum, when = maximum.copy(), when.copy()
    for cycle in range(MAX_FREE_VIBRATION_PERIODS + 1):
        elapsed = cycle * period
        decay = np.exp(consts.pole.real * elapsed)
        bound = np.abs(phi) @ (np.abs(weight * decay)[:, None] * np.abs(state))
        open_rows = np.nonzero(np.any(bound > maximum * (1 + 1e-9), axis=0))[0]
        if open_rows.size == 0 or cycle == MAX_FREE_VIBRATION_PERIODS:
            break
        growth = np.exp(np.outer(consts.pole, elapsed + steps))  # (n_modes, n_steps)
        modal = ((weight[:, None] * growth)[:, None, :] * state[:, open_rows, None]).real
        values = np.abs(np.einsum("pm,msn->psn", phi, modal))
        peak = values.max(axis=2)
        improved = peak > maximum[:, open_rows]
        arg_time = t_end[open_rows] + elapsed + steps[values.argmax(axis=2)]
        maximum[:, open_rows] = np.where(improved, peak, maximum[:, open_rows])
        when[:, open_rows] = np.where(improved, arg_time, when[:, open_rows])
    complete = np.ones(maximum.shape[1], dtype=bool)
    complete[open_rows] = False
    return maximum, when, complete


def _speed_blocks(speeds: np.ndarray, crossing_length: float, dt: float) -> list[np.ndarray]:
    """Indices of speeds, slowest first, in groups that share one time grid.

    A group holds up to SPEED_BLOCK speeds and at most BLOCK_SAMPLES samples in all on the grid
    of its slowest speed, which bounds memory for slow, long crossings.
    """
    order = np.argsort(speeds)
    blocks, start = [], 0
    while start < order.size:
        samples = crossing_length / speeds[order[start]] / dt
        size = int(max(1, min(SPEED_BLOCK, BLOCK_SAMPLES // max(samples, 1.0))))
        blocks.append(order[start : start + size])
        start += size
    return blocks


def sweep(
    beam: SimplySupportedBeam,
    train: AxleTrain,
    speeds: np.ndarray,
    points: np.ndarray,
    time_step: float | None = None,
) -> SweepResult:
    """Maximum displacement and acceleration of `beam` under `train` at every speed.

    Args:
        beam: modal model of the bridge.
        train: axle offsets [m] and loads [N].
        speeds: train speeds [m/s], positive.
        points: output positions along the span [m].
        time_step: sampling step [s]; default from `time_step_for` at the highest speed.
    """
    speeds = np.asarray(speeds, dtype=float)
    points = np.atleast_1d(np.asarray(points, dtype=float))
    if speeds.size == 0 or np.any(speeds <= 0):
        raise MovingLoadError("speeds must be positive and at least one")
    active = _active_modes(beam, points)
    if not active.any():
        raise MovingLoadError("no retained mode moves the requested output points (points on the supports?)")
    model = SimplySupportedBeam(
        span=beam.span,
        mass_per_length=beam.mass_per_length,
        bending_stiffness=beam.bending_stiffness,
        mode_numbers=beam.mode_numbers[active],
        damping_ratios=beam.damping_ratios[active],
    )
    dt = time_step if time_step is not None else time_step_for(beam, float(speeds.max()))
    shape = (points.size, speeds.size)
    out = {k: np.zeros(shape) for k in ("dmax", "dtime", "amax", "atime")}
    complete = np.ones(speeds.size, dtype=bool)
    for idx in _speed_blocks(speeds, train.length + beam.span, dt):
        consts = _mode_constants(model, speeds[idx])
        block = _block(model, train, speeds[idx], dt, consts, points)
        refined, grid_end = _refined_maxima(block, consts)
        for (maximum, when), (kind, vkey, tkey) in zip(refined, (("displacement", "dmax", "dtime"), ("acceleration", "amax", "atime"))):
            maximum, when, done = _free_vibration_maxima(block, consts, kind, maximum, when, grid_end)
            out[vkey][:, idx] = maximum
            out[tkey][:, idx] = when
            complete[idx] &= done
    return SweepResult(
        train=train.name,
        speeds=speeds,
        points=points,
        displacement_max=out["dmax"].T,
        displacement_time=out["dtime"].T,
        acceleration_max=out["amax"].T,
        acceleration_time=out["atime"].T,
        free_vibration_complete=complete,
        time_step=dt,
    )


def time_history(
    beam: SimplySupportedBeam,
    train: AxleTrain,
    speed: float,
    points: np.ndarray,
    time_step: float | None = None,
) -> TimeHistory:
    """Sampled displacement and acceleration of one train at one speed (exact at the samples)."""
    points = np.atleast_1d(np.asarray(points, dtype=float))
    speeds = np.array([float(speed)])
    dt = time_step if time_step is not None else time_step_for(beam, float(speed))
    consts = _mode_constants(beam, speeds)
    block = _block(beam, train, speeds, dt, consts, points)
    displacement, acceleration = _grid(block, consts, slice(0, 1), block["n_samples"])
    return TimeHistory(
        train=train.name,
        speed=float(speed),
        points=points,
        time=dt * np.arange(block["n_samples"]),
        displacement=displacement[:, 0, :].T,
        acceleration=acceleration[:, 0, :].T,
        last_axle_exit=float(block["last_exit"][0]),
    )
