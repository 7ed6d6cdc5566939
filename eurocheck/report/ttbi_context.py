"""The report's coupled-analysis (TTBI) section as flat, already formatted data: the per-train
wheel and carbody maxima, the profiles' sigma, the time step and its check, the 3D running-safety
rows and figures, the vehicles' critical speeds (imported by `context.build` for TTBI runs only)."""

from __future__ import annotations

import numpy as np

from eurocheck.analysis import AnalysisResult
from eurocheck.checks.evaluate import CheckResult
from eurocheck.report.context import kmh
from eurocheck.report.figures import Figure
from eurocheck.units import format_quantity, ureg


def ttbi_section(result: AnalysisResult, checks: list[CheckResult]) -> dict:
    """The coupled analysis: per-train wheel and carbody maxima, profile statistics, time step."""
    from eurocheck.ttbi.processing import maxima
    from eurocheck.ttbi.sweep import filtered_wheel_force

    settings = result.case.ttbi
    rows = []
    for r in result.trains:
        e, s = r.ttbi, r.sweep
        iu, ic, im = int(np.argmax(e.wheel_unloading)), int(np.argmax(e.carbody_acceleration)), int(np.argmin(e.min_wheel_force))
        seed = (lambda k: f", seed {e.seeds[k]}" if e.seeds else "")  # noqa: E731
        rows.append(
            {
                "train": r.train.name,
                "unloading": f"{e.wheel_unloading[iu]:.3f}",
                "unloading_at": f"{kmh(s.speeds[iu])}{seed(e.unloading_realisation[iu])}",
                "carbody": format_quantity(e.carbody_acceleration[ic], "m/s^2", 3),
                "carbody_at": f"{kmh(s.speeds[ic])}{seed(e.carbody_realisation[ic])}",
                "min_force": format_quantity(e.min_wheel_force[im] / 1e3, "kN", 3),
                "min_force_at": kmh(s.speeds[im]),
                "lift_off": ("yes" if e.lift_off.any() else "no") + (" (off the deck: yes)" if e.lift_off_elsewhere.any() else ""),
            }
        )
    first = result.trains[0].ttbi
    sigma = ""
    if first.profile_sigma_d1:
        measured = ", ".join(f"{1e3 * v:.2f}" for v in first.profile_sigma_d1)
        target = f"; PSD target {1e3 * first.profile_sigma_target:.2f} mm" if first.profile_sigma_target is not None else ""
        over = "over the measured file (ttbi.profile_file)" if settings.irregularity == "file" else "for the profiles used"
        sigma = f"σ in the D1 band (3-25 m, 4th-order Butterworth): {measured} mm {over}{target}."
    check = result.ttbi_step_check
    step = f"Time step {1e3 * first.time_step:.4f} ms (1/40 of the shortest contact or suspension period, within the track's stability limit; the bridge's modes are integrated exactly over each step)."
    if check is not None:
        crossings = check.get("crossings")
        if crossings and len(crossings) > 1:
            each = ", ".join(f"{c['train']} at {c['speed_kmh']:.0f} km/h" + (f", seed {c['seed']}" if c.get("seed") is not None else "") + f": {100 * c['relative_change']:.3f} %" for c in crossings)
            step += f" The governing crossings of the deck acceleration, the unloading, Nadal, the guiding forces and the Messina coefficients run again with half the step move their maxima by at most ({each})."
        else:
            step += f" The governing crossing ({check['train']} at {check['speed_kmh']:.0f} km/h) run again with half the step moves its maxima by {100 * check['relative_change']:.3f} %."
    # a speed whose every crossing failed has no maxima (gaps in the figures, not zeros)
    curves_u = [(r.train.name, r.sweep.speeds * 3.6, np.where(r.loaded, r.ttbi.wheel_unloading, np.nan)) for r in result.trains]
    curves_c = [(r.train.name, r.sweep.speeds * 3.6, np.where(r.loaded, r.ttbi.carbody_acceleration, np.nan)) for r in result.trains]
    unloading_limits = [c.limit for c in checks if c.rule.quantity == "wheel_unloading" and c.limit is not None]
    comfort_limits = [c.limit for c in checks if c.rule.quantity == "carbody_acceleration" and c.limit is not None]
    figures = {
        "unloading": Figure("envelope_figure", (curves_u, "Max. wheel unloading 1 − Q/Q0 [-]"), {"limit": unloading_limits[0] if unloading_limits else None, "limit_label": "limit" if unloading_limits else ""}),
        "carbody": Figure("envelope_figure", (curves_c, "Max. carbody acceleration [m/s²]"), {"limit": comfort_limits[0] if comfort_limits else None, "limit_label": "limit" if comfort_limits else ""}),
        "wheel_force": None,  # drawn below where a crossing governs the unloading (none where every crossing failed)
    }
    governing = (result.ttbi_governing or {}).get("wheel_unloading")
    if governing is not None:
        train_name, speed, _, crossing_result, _ = governing
        wheel = maxima(crossing_result, result.bridge.deck_length).unloading_wheel  # the wheel the unloading check found
        t0 = -crossing_result.x_front0 / crossing_result.speed + crossing_result.wheel_offsets[wheel] / crossing_result.speed
        figures["wheel_force"] = Figure(
            "history_figure",
            (
                crossing_result.time - t0,
                filtered_wheel_force(crossing_result, wheel) / 1e3,
                "Wheel force, 20 Hz low-pass [kN]",
                f"{train_name} at {kmh(speed)}: " + (f"wheel {wheel + 1} (wheelset {wheel // 2 + 1}, {'left' if wheel % 2 == 0 else 'right'})" if settings.model == "3d" else f"wheelset {wheel + 1}"),
                result.bridge.deck_length / crossing_result.speed,
            ),
            {"xlabel": "Time from the wheelset's arrival on the deck [s]", "exit_label": " the wheelset leaves the deck"},
        )
    safety_rows = []
    if settings.model == "3d":
        safety_rows = _running_safety_rows(result)
        figures.update(_running_safety_figures(result, checks))
    return {
        "safety_rows": safety_rows,
        "hunting": [_hunting_text(h) for h in result.vehicle_critical_speeds],
        "settings": (
            f"Track model '{settings.track}', {settings.contact} wheel-rail contact, irregularity '{settings.irregularity}'"
            + (f" ({settings.realisations} realisation(s), seeds from {settings.seed})" if first.seeds else "")
            + f", {format_quantity(settings.approach, 'm', 3)} of track before and after the deck."
        ),
        "sigma": sigma,
        "step": step,
        "rows": rows,
        "figures": figures,
    }


#: The 3D running-safety and lateral maxima the report lists: SafetyEnvelope key, label, SI unit, shown unit.
RUNNING_SAFETY_ROWS = (
    ("nadal", "Nadal quotient Y/Q", "", ""),
    ("unloading", "Wheel unloading 1 − Q/Q0", "", ""),
    ("guiding_force_sum", "Sum of guiding forces ΣY, 2 m mean", "N", "kN"),
    ("instability_rms", "ΣY sliding rms (instability)", "N", "kN"),
    ("overturning", "Overturning coefficient C_ovt", "", ""),
    ("derailment", "Derailment coefficient C_d", "", ""),
    ("carbody_lateral_acceleration", "Lateral carbody acceleration", "m/s^2", "m/s^2"),
    ("deck_lateral_acceleration", "Lateral deck acceleration", "m/s^2", "m/s^2"),
    ("wheelset_lateral_offset", "Wheelset lateral offset", "m", "mm"),
)


def _running_safety_rows(result: AnalysisResult) -> list[dict]:
    """Per train and quantity of the 3D model: the largest value over the speeds, the speed and
    realisation that gave it and the governing wheel (or wheelset) with its position."""
    rows = []
    rigid_deck = not result.bridge.as_modal().has_lateral
    for r in result.trains:
        e, speeds = r.ttbi, r.sweep.speeds
        if e.running_safety is None:
            continue
        for key, label, unit, shown in RUNNING_SAFETY_ROWS:
            values = e.running_safety.values[key]
            if key == "deck_lateral_acceleration" and rigid_deck:
                rows.append({"train": r.train.name, "quantity": label, "value": "not computed", "at": "", "where": "laterally rigid deck (no lateral shapes)"})
                continue
            if not np.any(np.isfinite(values)):
                rows.append({"train": r.train.name, "quantity": label, "value": "not computed", "at": "", "where": ""})
                continue
            i = int(np.nanargmax(values))
            value = format_quantity(ureg.Quantity(values[i], unit).to(shown).magnitude, shown, 3) if unit else f"{values[i]:.3f}"
            seed = f", seed {e.seeds[e.running_safety.realisation[key][i]]}" if e.seeds else ""
            rows.append({"train": r.train.name, "quantity": label, "value": value, "at": f"{kmh(speeds[i])}{seed}", "where": e.running_safety.where[key][i]})
        flange = [kmh(v) for v, touched in zip(speeds, e.running_safety.flange_contact) if touched]
        rows.append({"train": r.train.name, "quantity": "Flange contact on the deck", "value": "yes" if flange else "no", "at": ", ".join(flange), "where": ""})
    return rows


def _hunting_text(h) -> str:
    """One vehicle train's linear critical speed as a sentence."""
    where = f"equivalent conicity {h.conicity:.3f} at {1e3 * h.amplitude:g} mm, searched {kmh(h.searched[0])} to {kmh(h.searched[1])}"
    if h.finding == "boundary":
        return f"{h.train}: {kmh(h.speed)}, hunting at {h.frequency:.2f} Hz, mostly {h.dominant_body} ({where})."
    if h.finding == "stable":
        return f"{h.train}: stable over the whole search ({where})."
    if h.finding == "not evaluated":
        return f"{h.train}: not evaluated: {h.reason}."
    return f"{h.train}: already unstable at the lowest searched speed ({where})."


def _running_safety_figures(result: AnalysisResult, checks: list[CheckResult]) -> dict[str, Figure]:
    """Nadal and the guiding forces against speed, every train; the governing Nadal wheel's history."""
    from eurocheck.ttbi.outcome3d import nadal_wheel_history

    def limit_of(quantity: str, plot_unit: str = ""):
        """The least limit of the checks of `quantity`, in the plot's unit (a limit is in its rule's unit)."""
        limits = [ureg.Quantity(c.limit, c.unit).to(plot_unit).magnitude for c in checks if c.rule.quantity == quantity and c.limit is not None]
        return {"limit": min(limits), "limit_label": "least limit"} if limits else {}

    trains = [r for r in result.trains if r.ttbi.running_safety is not None]
    nadal = [(r.train.name, r.sweep.speeds * 3.6, r.ttbi.running_safety.values["nadal"]) for r in trains]
    guiding = [(r.train.name, r.sweep.speeds * 3.6, r.ttbi.running_safety.values["guiding_force_sum"] / 1e3) for r in trains]
    figures = {
        "nadal": Figure("envelope_figure", (nadal, "Max. Nadal quotient Y/Q [-]"), limit_of("nadal_index")),
        "guiding": Figure("envelope_figure", (guiding, "Max. sum of guiding forces, 2 m mean [kN]"), limit_of("guiding_force_sum", "kN")),
        "nadal_history": None,  # drawn below where a crossing governs Nadal
        "lateral_force_history": None,
    }
    governing = (result.ttbi_governing or {}).get("nadal")
    if governing is not None:
        train_name, speed, _, view, _ = governing
        history = nadal_wheel_history(view, result.bridge.deck_length)
        if history is not None:
            title = f"{train_name} at {kmh(speed)}: {history.label}"
            options = {"xlabel": "Time from the wheel's arrival on the deck [s]", "exit_label": " the wheel leaves the deck"}
            figures["nadal_history"] = Figure("history_figure", (history.time, history.nadal, "Y/Q, 20 Hz low-pass [-]", title, history.deck_exit), options)
            figures["lateral_force_history"] = Figure("history_figure", (history.time, history.Y / 1e3, "Lateral force Y, 20 Hz low-pass [kN]", title, history.deck_exit), options)
    return figures
