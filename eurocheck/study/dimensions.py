"""The dimensions of a study's population, for its report: each way its cases differ (the base
file, or an axis), with the value of every case as written and as a number where it is one."""

from __future__ import annotations

import json
import math
import re
from dataclasses import dataclass

import numpy as np
import pandas as pd

from eurocheck.study import summary
from eurocheck.study.spec import Study

#: Most envelope figures against speed (one per base group).
MAX_SPEED_FIGURES = 6

_NUMBER_WITH_UNIT = re.compile(r"^\s*([-+]?(?:\d+\.?\d*|\.\d+)(?:[eE][-+]?\d+)?)\s*(.*?)\s*$")


@dataclass(frozen=True)
class Dimension:
    """One way the cases differ: the base file, or an axis (rules.sets apart).

    `text` and `number` are per case; `number` is None for every case of a non-numeric axis.
    """

    key: str
    label: str
    unit: str
    text: dict  # case -> value as written
    number: dict  # case -> float or None
    order: list  # the distinct texts in the study's order


def split_number(value) -> tuple[float, str] | None:
    """(number, unit) of 20, 2.5, "15 m" or "1.5 %"; None for text, lists, true/false."""
    if isinstance(value, bool):
        return None
    if isinstance(value, (int, float, np.integer, np.floating)):
        return (float(value), "") if math.isfinite(float(value)) else None
    match = _NUMBER_WITH_UNIT.match(str(value)) if isinstance(value, str) else None
    if match is None or match.group(2).startswith(("[", "{")):
        return None
    return float(match.group(1)), match.group(2)


def case_bases(study: Study, cases: list[int]) -> dict[int, int]:
    """Each case's base (its index in study.bases): the cases are numbered in the order of the
    study's points (eurocheck.study.axes.points), base by base."""
    from eurocheck.study.axes import points

    found = points(study)
    return {c: found[c].base for c in cases if c < len(found)}


def base_labels(study: Study) -> list[str]:
    """A name per base: the file name, or its folder and name when two bases share a name."""
    names = [p.name for p in study.bases]
    if len(set(names)) == len(names):
        return names
    folders = [p.parent.name for p in study.bases]
    return folders if len(set(folders)) == len(folders) else [f"{i}: {p.parent.name}/{p.name}" for i, p in enumerate(study.bases)]


def base_spans(study: Study) -> list[str | None]:
    """bridge.span as written in each base file (None where it has none, e.g. a continuous bridge)."""
    from eurocheck.config.loader import read_table

    spans = []
    for path in study.bases:
        span = read_table(path).get("bridge", {}).get("span")
        spans.append(str(span) if span is not None else None)
    return spans


def dimensions(study: Study, rows: pd.DataFrame, cases: list[int]) -> list[Dimension]:
    """The base (when there are several) and every axis but rules.sets with more than one value."""
    per_case = rows.drop_duplicates("case").set_index("case")
    dims = []
    if len(study.bases) > 1:
        base_of = case_bases(study, cases)
        labels, spans = base_labels(study), base_spans(study)
        use_span = all(s is not None for s in spans) and len(set(spans)) == len(spans) and not any(a.key == "bridge.span" for a in study.axes)
        texts = {c: (spans[base_of[c]] if use_span else labels[base_of[c]]) for c in cases}
        parsed = {c: split_number(t) if use_span else None for c, t in texts.items()}
        order = [spans[i] if use_span else labels[i] for i in range(len(study.bases))]
        dims.append(_dimension("bridge.span (base)" if use_span else "base", "span (from the base file)" if use_span else "base file", texts, parsed, order))
    for axis in study.axes:
        if axis.key == summary.RULE_SETS_AXIS or axis.key not in per_case.columns:
            continue
        texts = {c: value_text(per_case.at[c, axis.key]) for c in cases}
        order = list(dict.fromkeys(texts[c] for c in cases))
        if len(order) < 2:
            continue
        parsed = {c: split_number(per_case.at[c, axis.key]) for c in cases}
        dims.append(_dimension(axis.key, axis.key, texts, parsed, order))
    return dims


def _dimension(key: str, label: str, texts: dict, parsed: dict, order: list) -> Dimension:
    units = {p[1] for p in parsed.values() if p is not None}
    numeric = all(p is not None for p in parsed.values()) and len(units) == 1
    number = {c: (p[0] if numeric else None) for c, p in parsed.items()}
    unit = units.pop() if numeric else ""
    if numeric:
        first = {t: number[c] for c, t in texts.items()}
        order = sorted(dict.fromkeys(order), key=lambda t: first.get(t, math.inf))
    return Dimension(key, label, unit, texts, number, [t for t in order if t in set(texts.values())])


def numeric_dimension(dims: list[Dimension]) -> Dimension | None:
    """The axis for the envelopes against an axis: a span if one varies, else the first numeric one."""
    numeric = [d for d in dims if all(v is not None for v in d.number.values())]
    spans = [d for d in numeric if "span" in d.key]
    return (spans or numeric or [None])[0]


def independent(dims: list[Dimension]) -> list[Dimension]:
    """The dimensions not fixed by an earlier one (zipped axes that change with the span, say):
    the ones that name a case."""
    kept: list[Dimension] = []
    for dim in dims:
        if not any(len({(k.text[c], dim.text[c]) for c in dim.text}) == len(k.order) for k in kept):
            kept.append(dim)
    return kept


def group_dimension(dims: list[Dimension]) -> Dimension | None:
    """The dimension whose values get a figure each (D5.1 Figure 13: one per bridge): the bases,
    else the first that names cases with at most MAX_SPEED_FIGURES values."""
    named = independent(dims)
    bases = [d for d in named if d.key in ("base", "bridge.span (base)")]
    fitting = [d for d in bases + named if len(d.order) <= MAX_SPEED_FIGURES]
    return fitting[0] if fitting else None


def case_name(dim: Dimension, case: int) -> str:
    return f"{dim.label.split(' (')[0]} = {dim.text[case]}"


def value_text(value) -> str:
    if isinstance(value, (float, np.floating)) and float(value).is_integer():
        return str(int(value))
    return value if isinstance(value, str) else json.dumps(value.item() if hasattr(value, "item") else value)
