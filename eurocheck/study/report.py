"""The study report: flat, already formatted data for templates/study.html.j2, and its PDF.

Everything comes from the study's tidy tables (eurocheck.study.table: `rows`, one per case, train
and speed; `checks`, one per case, train and rule) and from the study file (its axes, and each
base's span when the bases are the population), so moving-load and TTBI studies are reported the
same way. The figures are StudyFigure / Figure descriptors drawn where the PDF is drawn.

    context = study_report_context(study, rows, checks)
    pdf = study_pdf(study, rows, checks)
"""

from __future__ import annotations

import json

import numpy as np
import pandas as pd

from eurocheck import __version__
from eurocheck.report.context import report_date
from eurocheck.report.figures import Figure
from eurocheck.study import summary
from eurocheck.study.charts import StudyFigure
from eurocheck.study.dimensions import Dimension, base_labels, base_spans, case_name, dimensions, group_dimension, independent, numeric_dimension, value_text
from eurocheck.study.maps import STATUS_CLASS, pass_fail_maps
from eurocheck.study.spec import Study

#: The main response first; each present column gets its envelopes (label, check ids containing).
RESPONSES = {
    "deck_acceleration_max": ("Max. deck acceleration [m/s²]", "deck-acceleration"),
    "wheel_unloading_max": ("Max. wheel unloading ΔQ/Q0 [-]", "unloading"),
    "wheel_unloading_3d_max": ("Max. wheel unloading ΔQ/Q0, 3D [-]", "unloading"),
    "nadal_max": ("Max. Nadal index Y/Q [-]", "nadal"),
    "carbody_acceleration_max": ("Max. carbody acceleration [m/s²]", "carbody-acceleration"),
}
#: The criteria plotted against the deck acceleration (D5.1 Figure 17: unloading, Nadal; Figure 22: coach acceleration).
CRITERIA_Y = ["wheel_unloading_max", "wheel_unloading_3d_max", "nadal_max", "carbody_acceleration_max"]
#: Used only when no running-safety criterion is in the table (a moving-load study).
FALLBACK_Y = ("deck_displacement_max", "Max. deck displacement [mm]", 1e3)
#: Fewest points for a regression line and r².
MIN_FIT_POINTS = 3
#: Most cases listed one by one (the tables hold them all).
MAX_CASES_LISTED = 120


def study_report_context(study: Study, rows: pd.DataFrame, checks: pd.DataFrame, map_axes: tuple[str, str] | None = None) -> dict:
    """The study report's context: axes and counts, envelopes against speed and against a
    numeric axis per train, pass/fail maps over two dimensions (`map_axes`: keys of axes or
    "base"; default the first two that vary and form a grid), criteria against each other with
    their regression, and the rule sets' pass shares and disagreements."""
    cases = sorted(int(c) for c in rows["case"].unique())
    dims = dimensions(study, rows, cases)
    verdicts = summary.case_verdicts(checks)
    by_set = verdicts_by_rule_set(checks)
    rule_sets = sorted(by_set)
    numeric = numeric_dimension(dims)
    return {
        "title": f"Study: {study.name}",
        "name": study.name,
        "version": __version__,
        "date": report_date(),
        "study_file": study.path.name,
        "combine": {"product": "combined as a product", "zip": "zipped value by value"}[study.combine] if len(study.axes) > 1 else "",
        "sample": f"a random sample of {study.sample} cases (seed {study.seed})" if study.sample else "",
        "defaults": list(study.defaults),
        "bases": _bases(study),
        "axes": _axes(study, rows),
        "counts": _counts(rows, checks, verdicts),
        "rule_sets": _shares(checks),
        "speed_figures": speed_envelopes(rows, checks, dims),
        "axis_figures": axis_envelopes(rows, checks, numeric) if numeric is not None else [],
        "axis_note": "" if numeric is not None else "No axis of the study is numeric (or all have one value): no envelope against an axis.",
        "maps": pass_fail_maps(dims, verdicts, by_set, map_axes),
        "criteria": criteria(rows, checks, dims),
        "disagreements": disagreement_rows(study, rows, verdicts, by_set, dims),
        "several_rule_sets": len(rule_sets) > 1,
        "cases": case_rows(rows, dims, verdicts)[:MAX_CASES_LISTED],
        "cases_left_out": max(0, len(cases) - MAX_CASES_LISTED),
    }


#: The part of the report that shows the coupled runs of [study.handoff].
COUPLED_HEADING = "Coupled analysis on each case's critical train and speeds"


def report_context(study: Study, rows: pd.DataFrame, checks: pd.DataFrame, coupled: tuple[pd.DataFrame, pd.DataFrame] | None = None) -> dict:
    """The whole report's context: the cover of the study (study_report_context) and its parts,
    the cases' sections and, where the study hands off to the coupled analysis, the same sections
    of the coupled runs with the critical train and speed band of each case."""
    context = study_report_context(study, rows, checks)
    parts = [{**_part(context), "number": "", "heading": ""}]
    if coupled is not None:
        from eurocheck.study.handoff import critical_points

        coupled_context = study_report_context(study, *coupled)
        critical = []
        coupled_rows = coupled[0]
        for case, (train, speed, acceleration) in sorted(critical_points(rows).items()):
            speeds = coupled_rows.loc[coupled_rows["case"] == case, "speed_kmh"]
            band = f"{speeds.min():g} to {speeds.max():g} km/h ({speeds.nunique()} speeds)" if len(speeds) else "not run"
            critical.append({"case": case, "train": train, "speed": f"{speed:g} km/h", "acceleration": f"{acceleration:.3g} m/s²", "band": band})
        intro = (
            "The moving-load sweep above names each case's critical train and speed (its largest deck acceleration); the coupled "
            "analysis (analysis.method = \"ttbi\", [study.handoff]) then runs that train alone over a band of speeds around it "
            "(the procedure of InBridge4EU D5.1, seed 002). The sections below are those of the coupled runs."
        )
        parts.append({**_part(coupled_context), "number": "C", "heading": COUPLED_HEADING, "intro": intro, "critical": critical})
    context["parts"] = parts
    return context


def _part(context: dict) -> dict:
    keys = ("speed_figures", "axis_figures", "axis_note", "maps", "criteria", "disagreements", "several_rule_sets", "cases", "cases_left_out")
    return {key: context[key] for key in keys}


def study_pdf(study: Study, rows: pd.DataFrame, checks: pd.DataFrame, coupled: tuple[pd.DataFrame, pd.DataFrame] | None = None) -> bytes:
    """The study report as PDF bytes (templates/study.html.j2, the main report's style); with the
    coupled runs' tables (rows, checks) where the study hands off."""
    from eurocheck.report import render

    return render.pdf_bytes(render.render_html(report_context(study, rows, checks, coupled), "study.html.j2"))


# ---------------------------------------------------------------- verdicts


def verdicts_by_rule_set(checks: pd.DataFrame) -> dict[str, dict[int, str]]:
    """Per rule set, each case's verdict over its trains and that rule set's checks."""
    found: dict[str, dict[int, str]] = {}
    for (rule_set, case), group in checks.groupby(["rule_set", "case"], sort=True):
        found.setdefault(str(rule_set), {})[int(case)] = summary._verdict(list(group["status"]))
    return found


def _shares(checks: pd.DataFrame) -> list[dict]:
    return [
        {"rule_set": name, "cases": s["cases"], "pass": s["pass"], "fail": s["fail"], "not_verified": s["not_verified"], "share": f"{100 * s['pass_share']:.1f} %"}
        for name, s in summary.rule_set_shares(checks).items()
    ]


def _counts(rows: pd.DataFrame, checks: pd.DataFrame, verdicts: dict[int, str]) -> dict:
    overall = list(verdicts.values())
    speeds = rows["speed_kmh"].astype(float)
    return {
        "cases": len(verdicts),
        "trains": ", ".join(dict.fromkeys(rows.sort_values("train_order", kind="stable")["train"])),
        "tasks": len(rows.drop_duplicates(["case", "train_order"])),
        "rows": len(rows),
        "speeds": f"{speeds.min():.0f} to {speeds.max():.0f} km/h" if len(speeds) else "—",
        "pass": overall.count("PASS"),
        "fail": overall.count("FAIL"),
        "not_verified": overall.count("NOT VERIFIED"),
        "checks": len(checks),
    }


def _bases(study: Study) -> list[dict]:
    labels = base_labels(study)
    spans = base_spans(study)
    return [{"label": labels[i], "file": f"{p.parent.name}/{p.name}", "span": spans[i] or "—"} for i, p in enumerate(study.bases)]


def _axes(study: Study, rows: pd.DataFrame) -> list[dict]:
    per_case = rows.drop_duplicates("case")
    found = []
    for axis in study.axes:
        values = list(dict.fromkeys(value_text(v) for v in per_case[axis.key])) if axis.key in per_case.columns else []
        found.append({"key": axis.key, "given": ", ".join(values), "count": len(values)})
    return found


# ---------------------------------------------------------------- limits from the checks table


def limits_for(checks: pd.DataFrame, id_part: str, scale: float = 1.0) -> list[tuple[str, float]]:
    """The distinct limits of the applicable checks whose id contains `id_part`: (label naming
    every rule with that limit, value), in increasing value."""
    if checks.empty:
        return []
    chosen = checks[checks["id"].str.contains(id_part, regex=False) & (checks["status"] != "NOT APPLICABLE") & checks["limit"].notna()]
    rules_of: dict[float, list[str]] = {}
    units: dict[float, str] = {}
    for (rule, limit, unit), _ in chosen.groupby(["id", "limit", "unit"], sort=True, dropna=False):
        value = float(limit) * scale
        rules_of.setdefault(value, []).append(str(rule))
        units[value] = unit.replace("^2", "²") if isinstance(unit, str) else ""
    return [(f"limit {value / scale:g} {units[value]} ({', '.join(rules)})".replace("  ", " "), value) for value, rules in sorted(rules_of.items())]


# ---------------------------------------------------------------- envelopes


def _envelope_over_cases(frame: pd.DataFrame, column: str) -> tuple[list, list]:
    """The maximum over the frame's cases of `column` at every speed any case has, each case's
    curve interpolated between its own speeds (the sweeps refine around their own peaks)."""
    frame = frame[frame[column].notna()]
    if frame.empty:
        return [], []
    speeds = np.unique(frame["speed_kmh"].to_numpy(float))
    envelope = np.full(speeds.size, -np.inf)
    for _, curve in frame.groupby("case", sort=True):
        curve = curve.sort_values("speed_kmh")
        x, y = curve["speed_kmh"].to_numpy(float), curve[column].to_numpy(float)
        inside = (speeds >= x[0]) & (speeds <= x[-1])
        envelope[inside] = np.maximum(envelope[inside], np.interp(speeds[inside], x, y))
    keep = np.isfinite(envelope)
    return speeds[keep].tolist(), envelope[keep].tolist()


def speed_envelopes(rows: pd.DataFrame, checks: pd.DataFrame, dims: list[Dimension]) -> list[dict]:
    """Per response present, the envelope against speed over the cases: one figure per value of
    the group dimension (the bases, or the first axis with few values: D5.1 Figure 13, one per
    bridge), one curve per train, or per train and the other axes when they give few curves."""
    group = group_dimension(dims)
    groups = [(f"{group.label.split(' (')[0]} {value}", [c for c, t in group.text.items() if t == value]) for value in group.order] if group else [("all cases", None)]
    others = [d for d in independent(dims) if d is not group]
    figures = []
    for column, (label, id_part) in RESPONSES.items():
        if column not in rows.columns or rows[column].notna().sum() == 0:
            continue
        limits = limits_for(checks, id_part)
        for title, members in groups:
            frame = rows if members is None else rows[rows["case"].isin(members)]
            curves = _speed_curves(frame, column, others)
            if not curves:
                continue
            worst = max(((name, s[int(np.argmax(v))], max(v)) for name, s, v in curves), key=lambda t: t[2])
            caption = f"{label.split(' [')[0]} against speed, {title}: the maximum over {_cases_text(frame)} at each speed. Largest: {worst[2]:.3g}{_unit_of(label)} ({worst[0]} at {worst[1]:.0f} km/h)."
            figures.append({"figure": Figure("overlay_figure", (curves, label, [(t.replace("limit ", ""), v) for t, v in limits])), "caption": caption})
    return figures


def _speed_curves(frame: pd.DataFrame, column: str, others: list[Dimension]) -> list[tuple[str, list, list]]:
    """(name, speeds, envelope) per train, or per train and the values of `others` in the frame
    when that gives at most ten curves."""
    cases = [int(c) for c in frame["case"].unique()]
    varying = [d for d in others if len({d.text[c] for c in cases}) > 1]
    trains = frame["train_order"].nunique()
    combos = len({tuple(d.text[c] for d in varying) for c in cases})
    split = varying and trains * combos <= 10
    curves = []
    for _, per_train in frame.groupby("train_order", sort=True):
        train = str(per_train["train"].iloc[0])
        if not split:
            speeds, values = _envelope_over_cases(per_train, column)
            if speeds:
                curves.append((train, speeds, values))
            continue
        key_of = {c: tuple(d.text[c] for d in varying) for c in cases}
        for key in dict.fromkeys(key_of[int(c)] for c in per_train["case"]):
            members = [c for c, k in key_of.items() if k == key]
            speeds, values = _envelope_over_cases(per_train[per_train["case"].isin(members)], column)
            if speeds:
                curves.append((f"{train}, {', '.join(key)}", speeds, values))
    return curves


def _unit_of(label: str) -> str:
    """' m/s²' of 'Max. deck acceleration [m/s²]'; '' for a ratio [-]."""
    unit = label.rsplit("[", 1)[-1].rstrip("]") if "[" in label else "-"
    return "" if unit == "-" else f" {unit}"


def _cases_text(frame: pd.DataFrame) -> str:
    n = frame["case"].nunique()
    return "the case" if n == 1 else f"its {n} cases"


def axis_envelopes(rows: pd.DataFrame, checks: pd.DataFrame, dim: Dimension) -> list[dict]:
    """Per response present, the maximum over speeds and the other axes against `dim`, per train."""
    positions = {t: dim.number[c] for c, t in dim.text.items()}
    xlabel = f"{dim.label} [{dim.unit}]" if dim.unit else dim.label
    figures = []
    for column, (label, id_part) in RESPONSES.items():
        if column not in rows.columns or rows[column].notna().sum() == 0:
            continue
        peaks = rows[rows[column].notna()].groupby(["train_order", "case"], sort=True).agg(train=("train", "first"), peak=(column, "max")).reset_index()
        peaks["x"] = [dim.number[int(c)] for c in peaks["case"]]
        curves = []
        for _, per_train in peaks.groupby("train_order", sort=True):
            line = per_train.groupby("x", sort=True)["peak"].max()
            curves.append((str(per_train["train"].iloc[0]), line.index.tolist(), line.tolist()))
        ticks = [(positions[t], t) for t in dim.order]
        caption = f"{label.split(' [')[0]} against {dim.label}: per train, the maximum over the speeds and the other axes."
        figures.append({"figure": StudyFigure("axis_envelope_figure", (curves, xlabel, label, limits_for(checks, id_part)), {"xticks": ticks}), "caption": caption})
    return figures


# ---------------------------------------------------------------- criteria against each other


def regression(x, y) -> tuple[float, float, float]:
    """(slope, intercept, r²) of the least-squares line y = slope x + intercept; r² = 1 - SSres/SStot
    (0 when y is constant)."""
    x, y = np.asarray(x, float), np.asarray(y, float)
    slope, intercept = np.polyfit(x, y, 1)
    residual = float(np.sum((y - (slope * x + intercept)) ** 2))
    total = float(np.sum((y - y.mean()) ** 2))
    return float(slope), float(intercept), (1.0 - residual / total) if total > 0 else 0.0


def criteria(rows: pd.DataFrame, checks: pd.DataFrame, dims: list[Dimension]) -> list[dict]:
    """The deck acceleration against each running-safety or comfort criterion present (every
    row a point: every case, train and speed, once for cases that repeat an analysis), or against
    the deck displacement in a moving-load study; the regression over all points and its r²."""
    x_column = "deck_acceleration_max"
    if x_column not in rows.columns:
        return []
    pairs = [(c, RESPONSES[c][0], 1.0, RESPONSES[c][1]) for c in CRITERIA_Y if c in rows.columns and rows[c].notna().any()]
    if not pairs and FALLBACK_Y[0] in rows.columns:
        pairs = [(FALLBACK_Y[0], FALLBACK_Y[1], FALLBACK_Y[2], None)]
    base = group_dimension(dims)
    found = []
    for column, ylabel, scale, id_part in pairs:
        # cases that differ only in rules.sets repeat one analysis: its rows count once
        both = rows[rows[x_column].notna() & rows[column].notna()].drop_duplicates(["train_order", "speed_kmh", x_column, column])
        x = both[x_column].to_numpy(float)
        y = both[column].to_numpy(float) * scale
        if base is not None:
            group_of = np.array([base.text[int(c)] for c in both["case"]])
            groups = [(f"{base.label.split(' (')[0]} {v}", x[group_of == v].tolist(), y[group_of == v].tolist()) for v in base.order if (group_of == v).any()]
        else:
            groups = [(str(t), both.loc[both["train"] == t, x_column].tolist(), (both.loc[both["train"] == t, column] * scale).tolist()) for t in dict.fromkeys(both["train"])]
        fit = regression(x, y) if len(x) >= MIN_FIT_POINTS and np.ptp(x) > 0 else None
        entry = {
            "x": RESPONSES[x_column][0],
            "y": ylabel,
            "points": int(len(x)),
            "slope": f"{fit[0]:.4g}" if fit else "—",
            "intercept": f"{fit[1]:.4g}" if fit else "—",
            "r2": f"{fit[2]:.3f}" if fit else "—",
            "fit": fit,
            "figure": StudyFigure("criteria_figure", (groups, RESPONSES[x_column][0], ylabel, fit, limits_for(checks, "deck-acceleration"), limits_for(checks, id_part) if id_part else [])),
            "caption": f"{ylabel.split(' [')[0]} against the deck acceleration, every case, train and speed ({len(x)} points), with the least-squares line"
            + (f": r² = {fit[2]:.3f}." if fit else f": fewer than {MIN_FIT_POINTS} points or one deck acceleration, no line."),
            "fallback": id_part is None,
        }
        found.append(entry)
    return found


# ---------------------------------------------------------------- rule sets: disagreements


def disagreement_rows(study: Study, rows: pd.DataFrame, verdicts: dict[int, str], by_set: dict[str, dict[int, str]], dims: list[Dimension]) -> list[dict] | None:
    """The cases on which the rule sets disagree: with rules.sets as an axis, the groups of cases
    that differ only in it (eurocheck.study.summary.disagreements); and each case judged by
    several rule sets at once whose verdict differs between them. None with a single rule set."""
    grouped = summary.disagreements(study, rows, verdicts) or []
    found = [
        {"where": ", ".join(f"{k} = {value_text(v)}" for k, v in d["where"].items()), "cases": ", ".join(str(c) for c in d["cases"]), "verdicts": "; ".join(f"{_sets(k)}: {v}" for k, v in d["verdicts"].items())}
        for d in grouped
    ]
    if len(by_set) < 2:
        return None
    named = independent(dims)
    for case in sorted(verdicts):
        seen = {name: judged[case] for name, judged in sorted(by_set.items()) if case in judged}
        if len(set(seen.values())) > 1:
            where = "; ".join(case_name(d, case) for d in named) or "—"
            found.append({"where": where, "cases": str(case), "verdicts": "; ".join(f"{k}: {v}" for k, v in seen.items())})
    return found


def _sets(value: str) -> str:
    """'["EN1990-A2", "D51-proposal"]' (a rules.sets value as JSON text) as 'EN1990-A2 + D51-proposal'."""
    try:
        parsed = json.loads(value)
    except ValueError:
        return value
    return " + ".join(str(v) for v in parsed) if isinstance(parsed, list) else value


# ---------------------------------------------------------------- the cases one by one


def case_rows(rows: pd.DataFrame, dims: list[Dimension], verdicts: dict[int, str]) -> list[dict]:
    """Per case: its values, the governing train and speed of the main response and its verdict."""
    main = "deck_acceleration_max"
    named = independent(dims)
    by_rule_sets = summary.RULE_SETS_AXIS in rows.columns and rows[summary.RULE_SETS_AXIS].nunique() > 1
    found = []
    for case, frame in rows.groupby("case", sort=True):
        case = int(case)
        values = "; ".join([case_name(d, case) for d in named] + ([f"rules.sets = {_sets(value_text(frame[summary.RULE_SETS_AXIS].iloc[0]))}"] if by_rule_sets else []))
        entry = {"case": case, "given": values or "—", "verdict": verdicts.get(case, "—"), "verdict_class": STATUS_CLASS.get(verdicts.get(case, ""), "")}
        valid = frame[frame[main].notna()] if main in frame.columns else frame.iloc[0:0]
        if len(valid):
            top = valid.loc[valid[main].idxmax()]
            entry |= {"peak": f"{top[main]:.3g} m/s²", "governing": f"{top['train']} at {top['speed_kmh']:.0f} km/h"}
        else:
            entry |= {"peak": "—", "governing": "—"}
        found.append(entry)
    return found
