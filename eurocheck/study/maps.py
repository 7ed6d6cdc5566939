"""The study report's pass/fail maps: the verdicts of the cases over two dimensions of the
population (eurocheck.study.dimensions), over all the rule sets and per rule set."""

from __future__ import annotations

from eurocheck.study.dimensions import Dimension

#: The CSS class of each verdict in the study report's maps and case table.
STATUS_CLASS = {"PASS": "pass", "FAIL": "fail", "NOT VERIFIED": "not-evaluated", "NOT EVALUATED": "not-evaluated"}


def pass_fail_maps(dims: list[Dimension], verdicts: dict[int, str], by_set: dict[str, dict[int, str]], map_axes: tuple[str, str] | None = None) -> list[dict]:
    """Maps of the verdicts over two dimensions: over all the rule sets, and per rule set when
    there are several. A cell aggregates the cases with those two values (over the other axes)."""
    if map_axes is not None:
        named = {d.key: d for d in dims}
        unknown = [k for k in map_axes if k not in named]
        if unknown:
            raise ValueError(f"map axes {unknown} are not dimensions of the study (those are {sorted(named)})")
        x_dim, y_dim = named[map_axes[0]], named[map_axes[1]]
    elif len(dims) >= 2:
        x_dim, y_dim = _grid_pair(dims)
    elif len(dims) == 1:
        x_dim, y_dim = dims[0], None
    else:
        return []
    views = [("all rule sets", verdicts)] + ([(name, v) for name, v in sorted(by_set.items())] if len(by_set) > 1 else [])
    return [map_table(title, x_dim, y_dim, judged) for title, judged in views]


def _grid_pair(dims: list[Dimension]) -> tuple[Dimension, Dimension | None]:
    """The first two dimensions that form a grid: their value pairs are more than the values of
    either (zipped axes, which change together, do not); the first alone when none do."""
    for i, first in enumerate(dims):
        for second in dims[i + 1 :]:
            pairs = {(first.text[c], second.text[c]) for c in first.text}
            if len(pairs) > max(len(first.order), len(second.order)):
                return first, second
    return dims[0], None


def map_table(title: str, x_dim: Dimension, y_dim: Dimension | None, verdicts: dict[int, str]) -> dict:
    """One map: columns the values of x_dim, rows those of y_dim (one row when None)."""
    y_values = y_dim.order if y_dim is not None else [""]
    table = []
    for y in y_values:
        cells = []
        for x in x_dim.order:
            members = [c for c, v in verdicts.items() if x_dim.text.get(c) == x and (y_dim is None or y_dim.text.get(c) == y)]
            cells.append(map_cell([verdicts[c] for c in members]))
        table.append({"label": y, "cells": cells})
    return {"title": title, "x": x_dim.label, "y": y_dim.label if y_dim is not None else "", "columns": list(x_dim.order), "rows": table, "corner_width": 26 if y_dim is not None else 18}


def map_cell(found: list[str]) -> dict:
    """A map cell: the verdict when all its cases agree, else how many cases have each verdict."""
    if not found:
        return {"text": "—", "class": "absent", "cases": 0}
    kinds = set(found)
    if len(kinds) == 1:
        verdict = found[0]
        return {"text": verdict if len(found) == 1 else f"{verdict} ({len(found)})", "class": STATUS_CLASS[verdict], "cases": len(found)}
    counts = [f"{found.count(v)} {v}" for v in ("PASS", "FAIL", "NOT VERIFIED") if v in kinds]
    return {"text": ", ".join(counts), "class": "mixed", "cases": len(found)}
