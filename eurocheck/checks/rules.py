"""Rule files: declarative limits, each with its standard, clause, source and confidence mark.

A rule file is TOML:

    [ruleset]
    id = "EN1990-A2"
    title = "..."
    standard = "EN 1990:2002+A1:2005"

    [[rules]]
    id = "EN1990-A2.deck-acceleration.ballasted"
    clause = "A2.4.4.2.1(4)P"
    title = "Peak vertical deck acceleration, ballasted track"
    quantity = "deck_acceleration_z"         # a name of checks.quantities.QUANTITIES
    statistic = "max"                        # max | min over every train, speed and point
    comparator = "<="                        # <= | < | >= | >
    limit = "3.5 m/s^2"                      # a quantity, or
    # limit_expression = "span / 600"        # an expression over named inputs (and tables)
    applies_when = { track_type = "ballasted" }   # value or list of values per named input
    topic = "deck-acceleration"              # optional: rules of other sets checking the same thing
    requires = "first_omitted_mode_frequency > max('30 Hz', 1.5 * n0, n3)"   # else NOT EVALUATED
    requires_text = "..."                    # said when `requires` is not met
    source = "..."
    confidence = "seed"                      # seed | public | verify
    [rules.tables.NAME]                      # optional chart kept as data, used as NAME(x)
    x_unit = "m"
    y_unit = ""
    points = [[0, 800], [10, 800]]
    [rules.inputs.NAME]                      # optional: a value the user gives in bridge.toml
    description = "..."                      #   ([rules.inputs] NAME = "70 deg"), used as NAME
    default = "75 deg"                       #   used (and reported as a default) when not given
    # unit = "deg"                           #   the input's unit; needed only without a default

Loading checks every rule: known quantity, limit of the quantity's dimension, well-formed
expressions over known names, finite limits, applies_when values that a case can have; any
problem names the file and the rule. Dimensions are checked by evaluating each expression at
stand-in values (every named input 1 in its unit, the declared inputs at their defaults); where
that hits a domain error (a division by zero, say) at a second set of stand-ins. An expression
that fails at every set of stand-ins, for whatever reason, stops the loading; one that fails
only at some values is NOT EVALUATED at those (checks.evaluate).
"""

from __future__ import annotations

import tomllib
from dataclasses import dataclass, field
from pathlib import Path
from typing import get_args

import numpy as np

from eurocheck.checks import expressions
from eurocheck.checks.quantities import NAMED_INPUTS, QUANTITIES, probe_variables
from eurocheck.config.schema import Analysis, Bridge, Track
from eurocheck.units import QuantityError, pint, quantity_from_text, unit_from_text, ureg  # pint as units imports it: without Dask

CONFIDENCE_MARKS = ("seed", "public", "verify")
COMPARATORS = ("<=", "<", ">=", ">")
STATISTICS = ("max", "min")

_RULE_KEYS = {
    "id", "clause", "title", "quantity", "statistic", "comparator", "limit", "limit_expression",
    "applies_when", "requires", "requires_text", "source", "confidence", "note", "unit", "tables", "topic",
    "inputs",
}  # fmt: skip
_INPUT_KEYS = {"description", "default", "unit"}
_RULESET_KEYS = {"id", "title", "standard", "edition", "note"}


def _choices(section: type, name: str) -> tuple[str, ...]:
    """The values a Literal field of bridge.toml's schema allows (one list, so they cannot drift)."""
    return get_args(section.model_fields[name].annotation)


#: The values each text-valued named input can take, for `applies_when` (a value outside them
#: would never match, and the rule would be silently not applicable). Read from bridge.toml's
#: choices (config/schema.py) where the named input is a schema field.
APPLIES_WHEN_VALUES: dict[str, tuple[str, ...]] = {
    "track_type": _choices(Track, "type"),
    "material": _choices(Bridge, "material"),
    "bridge_type": _choices(Bridge, "type"),
    "track_maintenance": _choices(Track, "maintenance"),
    "analysis_method": _choices(Analysis, "method"),
    # These two are not schema fields but values checks/quantities.py derives (from the spans and
    # continuity, and from the boolean track.combined_track_bridge_response): kept by hand.
    "deck_arrangement": ("single deck", "multi-deck"),
    "track_bridge_response": ("combined", "neglected"),
}


class RuleFileError(Exception):
    """A rule file that cannot be used; the message names the file and the rule."""


@dataclass(frozen=True)
class RuleInput:
    """A named input that a rule takes from bridge.toml ([rules.inputs] NAME = value)."""

    name: str
    unit: str  # the unit the value is shown in; "" for a plain number
    is_angle: bool  # then a plain number is refused (it would silently be radians)
    description: str = ""
    default: pint.Quantity | None = None
    default_text: str = ""

    @property
    def key(self) -> str:
        return f"rules.inputs.{self.name}"

    def value_of(self, given: object) -> pint.Quantity:
        """The value bridge.toml gives (a quantity string or a number); ValueError if it is
        not of this input's kind."""
        try:
            value = quantity_from_text(given) if isinstance(given, str) else ureg.Quantity(float(given))
        except (QuantityError, TypeError, ValueError, OverflowError):
            raise ValueError(f"{given!r} is not a quantity") from None
        if not np.isfinite(value.magnitude):
            raise ValueError(f"{given!r} is not a finite number")
        if value.dimensionality != ureg.Quantity(1.0, self.unit).dimensionality or expressions.is_angle(value) != self.is_angle:
            raise ValueError(f"{given!r} is not {self.kind}")
        return value

    def accepts(self, given: object) -> bool:
        try:
            self.value_of(given)
        except ValueError:
            return False
        return True

    @property
    def kind(self) -> str:
        if self.is_angle:
            return "an angle such as '70 deg'"
        return "a plain number such as 0.4" if self.unit == "" else f"a quantity in {self.unit}"


@dataclass(frozen=True)
class Rule:
    id: str
    standard: str
    clause: str
    title: str
    quantity: str
    statistic: str
    comparator: str
    limit_text: str
    limit_is_expression: bool
    limit: expressions.Expression
    display_unit: str
    applies_when: dict[str, tuple[str, ...]]
    requires: expressions.Expression | None
    requires_text: str
    source: str
    confidence: str
    note: str
    tables: dict[str, expressions.Table] = field(default_factory=dict)
    inputs: dict[str, RuleInput] = field(default_factory=dict)  # named inputs from bridge.toml
    ruleset: str = ""
    file: str = ""
    topic: str = ""  # rules of different sets that check the same thing share a topic (one row in comparisons)
    origin: str = "shipped"  # or "user": a rule file named in bridge.toml
    override: str = ""  # what bridge.toml changed, and why


@dataclass(frozen=True)
class RuleSet:
    id: str
    title: str
    standard: str
    file: str
    rules: tuple[Rule, ...]


def load_rule_file(path: str | Path) -> RuleSet:
    path = Path(path)
    try:
        data = tomllib.loads(path.read_text(encoding="utf-8-sig"))
    except (OSError, UnicodeDecodeError) as exc:
        raise RuleFileError(f"{path}: cannot read the rule file ({exc})") from None
    except tomllib.TOMLDecodeError as exc:
        raise RuleFileError(f"{path}: TOML syntax error: {exc}") from None
    head = data.get("ruleset")
    if not isinstance(head, dict):
        raise RuleFileError(f"{path}: expected a [ruleset] table with id, title and standard")
    unknown = set(head) - _RULESET_KEYS
    missing = {"id", "title", "standard"} - set(head)
    if unknown or missing:
        raise RuleFileError(f"{path}: [ruleset] " + "; ".join(filter(None, [f"unknown keys {sorted(unknown)}" if unknown else "", f"missing keys {sorted(missing)}" if missing else ""])))
    raw_rules = data.get("rules", [])
    if not isinstance(raw_rules, list) or not raw_rules:
        raise RuleFileError(f"{path}: expected at least one [[rules]] table")
    extra = set(data) - {"ruleset", "rules"}
    if extra:
        raise RuleFileError(f"{path}: unknown top-level tables {sorted(extra)}; expected [ruleset] and [[rules]]")
    rules, seen = [], set()
    for index, raw in enumerate(raw_rules):
        rule = _parse_rule(path, index, raw, head)
        if rule.id in seen:
            raise RuleFileError(f"{path}: rule {rule.id!r}: the id is used twice")
        seen.add(rule.id)
        rules.append(rule)
    return RuleSet(head["id"], head["title"], head["standard"], str(path), tuple(rules))


def _parse_rule(path: Path, index: int, raw: dict, head: dict) -> Rule:
    name = raw.get("id", f"#{index + 1}") if isinstance(raw, dict) else f"#{index + 1}"

    def fail(message: str) -> RuleFileError:
        return RuleFileError(f"{path}: rule {name!r}: {message}")

    if not isinstance(raw, dict):
        raise fail("expected a table")
    unknown = set(raw) - _RULE_KEYS
    if unknown:
        raise fail(f"unknown keys {sorted(unknown)}")
    for key in ("id", "clause", "title", "quantity", "comparator", "source", "confidence"):
        if not isinstance(raw.get(key), str) or not raw[key].strip():
            raise fail(f"expected the text key '{key}'")
    quantity = QUANTITIES.get(raw["quantity"])
    if quantity is None:
        raise fail(f"unknown quantity {raw['quantity']!r}; expected one of {', '.join(QUANTITIES)}")
    statistic = raw.get("statistic", "max")
    if statistic not in STATISTICS:
        raise fail(f"statistic {statistic!r}; expected one of {', '.join(STATISTICS)}")
    if raw["comparator"] not in COMPARATORS:
        raise fail(f"comparator {raw['comparator']!r}; expected one of {', '.join(COMPARATORS)}")
    if raw["confidence"] not in CONFIDENCE_MARKS:
        raise fail(f"confidence {raw['confidence']!r}; expected one of {', '.join(CONFIDENCE_MARKS)}")
    tables = {key: _parse_table(fail, key, value) for key, value in (raw.get("tables") or {}).items()}
    inputs = {key: _parse_input(fail, key, value, tables) for key, value in (raw.get("inputs") or {}).items()}
    if ("limit" in raw) == ("limit_expression" in raw):
        raise fail("expected exactly one of 'limit' (a quantity) or 'limit_expression'")
    is_expression = "limit_expression" in raw
    text = raw["limit_expression"] if is_expression else raw["limit"]
    limit = parse_limit(fail, text, is_expression, tables, raw["quantity"], inputs)
    requires = _parse_requires(fail, raw["requires"], tables, inputs) if "requires" in raw else None
    applies = _parse_applies_when(fail, raw.get("applies_when") or {})
    display = raw.get("unit", quantity.display_unit)
    try:
        ureg.Quantity(1.0, quantity.unit).to(unit_from_text(display))
    except (QuantityError, pint.errors.DimensionalityError):
        raise fail(f"unit {display!r} cannot show {raw['quantity']} (in {quantity.unit})") from None
    return Rule(
        id=raw["id"],
        standard=head["standard"],
        clause=raw["clause"],
        title=raw["title"],
        quantity=raw["quantity"],
        statistic=statistic,
        comparator=raw["comparator"],
        limit_text=text,
        limit_is_expression=is_expression,
        limit=limit,
        display_unit=display,
        applies_when=applies,
        requires=requires,
        requires_text=raw.get("requires_text", raw.get("requires", "")),
        source=raw["source"],
        confidence=raw["confidence"],
        note=raw.get("note", ""),
        tables=tables,
        inputs=inputs,
        ruleset=head["id"],
        file=str(path),
        topic=raw.get("topic", ""),
    )


def _parse_requires(fail, text, tables: dict, inputs: dict) -> expressions.Expression:
    """The precondition `requires`: an expression over known names that is true or false."""
    try:
        requires = expressions.parse(text)
        _check_names(fail, requires, tables, inputs)
        outcome = _probe(requires, inputs, _probe_tables(tables))
    except expressions.ExpressionError as exc:
        raise fail(f"requires: {exc}") from None
    if not isinstance(outcome, bool):
        raise fail(f"requires {text!r} must be a comparison (true or false)")
    return requires


def _parse_applies_when(fail, raw: dict) -> dict[str, tuple[str, ...]]:
    """applies_when: per text-valued named input, the values (one or a list) for which the rule
    applies; each must be one a case can have, or the rule would never apply."""
    applies = {}
    for key, value in raw.items():
        if key not in APPLIES_WHEN_VALUES:
            keys = ", ".join(f"{k} ({' | '.join(v)})" for k, v in APPLIES_WHEN_VALUES.items())
            raise fail(f"applies_when key {key!r}; expected one of {keys}")
        values = value if isinstance(value, list) else [value]
        if not values or not all(isinstance(v, str) for v in values):
            raise fail(f"applies_when.{key}: expected a text value or a list of them; found {value!r}")
        allowed = APPLIES_WHEN_VALUES[key]
        never = [v for v in values if v not in allowed]
        if never:
            raise fail(f"applies_when.{key}: expected {' or '.join(repr(v) for v in allowed)}; found {never[0]!r}, which no bridge has")
        applies[key] = tuple(values)
    return applies


def parse_limit(fail, text, is_expression: bool, tables: dict, quantity_name: str, inputs: dict | None = None) -> expressions.Expression:
    """A limit (quantity string or expression), checked for names and for the quantity's dimension.

    `fail(message)` builds the exception to raise, naming the file and rule; `inputs` are the
    rule's declared named inputs (RuleInput by name).
    """
    inputs = inputs or {}
    quantity = QUANTITIES[quantity_name]
    if not isinstance(text, str):
        raise fail(f"limit {text!r} is not a string such as '3.5 m/s^2'")
    if not is_expression:
        try:
            quantity_from_text(text)
        except QuantityError as exc:
            raise fail(f"limit: expected a finite quantity in {quantity.display_unit}; found {exc}") from None
    try:
        limit = expressions.parse(text if is_expression else repr(text))
        _check_names(fail, limit, tables, inputs)
        probe = _probe(limit, inputs, _probe_tables(tables))
    except expressions.DomainError as exc:
        raise fail(f"limit {text!r}: expected a finite value at the stand-in values of its inputs; found {exc}") from None
    except expressions.ExpressionError as exc:
        raise fail(str(exc)) from None
    if isinstance(probe, (bool, str)):
        raise fail(f"limit {text!r}: expected a quantity in {quantity.unit}; found {'a comparison' if isinstance(probe, bool) else 'text'}")
    probe = probe if isinstance(probe, pint.Quantity) else ureg.Quantity(probe)
    if probe.dimensionality != ureg.Quantity(1.0, quantity.unit).dimensionality:
        raise fail(f"limit {text!r} has dimension {probe.dimensionality}, but {quantity_name} is in {quantity.unit}")
    return limit


def _check_names(fail, expression: expressions.Expression, tables: dict, inputs: dict | None = None) -> None:
    unknown = expression.names - set(NAMED_INPUTS) - set(inputs or {})
    if unknown:
        raise fail(
            f"unknown name(s) {', '.join(sorted(unknown))} in {expression.text!r}; known: {', '.join(NAMED_INPUTS)}"
            " (a value to take from bridge.toml is declared in [rules.inputs.NAME])"
        )
    calls = expression.calls - set(tables) - set(expressions.FUNCTIONS)
    if calls:
        raise fail(f"unknown function(s) {', '.join(sorted(calls))} in {expression.text!r}; known: {', '.join(expressions.FUNCTIONS)} and the rule's tables")


#: Magnitudes of the stand-in values at which expressions are evaluated to check their dimension.
_PROBE_MAGNITUDES = (1.0, 2.5)


def _probe_tables(tables: dict) -> dict:
    """Stand-ins for the rule's tables: 1 in the table's y unit, whatever the argument."""
    return {k: (lambda *x, t=t: ureg.Quantity(1.0, t.y_unit)) for k, t in tables.items()}


def _probe(expression: expressions.Expression, inputs: dict, tables: dict):
    """`expression` evaluated at stand-in values; a DomainError only if every set of stand-ins
    hits one. Every other fault (ExpressionError: names, dimensions, operands) is raised at once:
    Expression.evaluate raises nothing else."""
    for k, magnitude in enumerate(_PROBE_MAGNITUDES):
        variables = {name: value * magnitude if isinstance(value, pint.Quantity) else value for name, value in probe_variables().items()}
        for name, given in inputs.items():
            stand_in = given.default if given.default is not None else ureg.Quantity(1.0, given.unit or "")
            variables[name] = stand_in * magnitude
        try:
            return expression.evaluate(variables, tables)
        except expressions.DomainError:
            if k == len(_PROBE_MAGNITUDES) - 1:
                raise


def _parse_input(fail, name: str, raw, tables: dict) -> RuleInput:
    """[rules.inputs.NAME]: description, default (a quantity string or a number) and/or unit."""
    where = f"input {name!r}"
    if not name.isidentifier() or name in NAMED_INPUTS or name in expressions.FUNCTIONS or name in tables:
        raise fail(f"{where}: the name must be a plain identifier that is not a built-in named input, a function or a table of the rule")
    if not isinstance(raw, dict) or set(raw) - _INPUT_KEYS or not ({"default", "unit"} & set(raw)):
        raise fail(f"{where}: expected a table with 'default' (a quantity such as '75 deg' or a number) and/or 'unit', and 'description'")
    default_raw, unit = raw.get("default"), raw.get("unit")
    default = None
    if default_raw is not None:
        if isinstance(default_raw, bool) or not isinstance(default_raw, (int, float, str)):
            raise fail(f"{where}: default {default_raw!r} is not a quantity string or a number")
        try:
            default = quantity_from_text(default_raw) if isinstance(default_raw, str) else ureg.Quantity(float(default_raw))
        except QuantityError as exc:
            raise fail(f"{where}: default: expected a quantity such as '75 deg'; found {exc}") from None
        if not np.isfinite(default.magnitude):
            raise fail(f"{where}: default: expected a finite number; found {default_raw!r}")
    if unit is None:
        unit = f"{default.units}" if not default.unitless else ""
    try:
        reference = ureg.Quantity(1.0, unit_from_text(unit))
        if default is not None:
            default.to(unit)
    except (QuantityError, pint.errors.DimensionalityError, TypeError):
        raise fail(f"{where}: unit {unit!r} is not a unit, or the default {default_raw!r} is not in it") from None
    is_angle = expressions.is_angle(reference)
    if default is not None and expressions.is_angle(default) != is_angle:
        raise fail(f"{where}: the default {default_raw!r} and the unit {unit!r} are not both angles")
    description = raw.get("description", "")
    if not isinstance(description, str):
        raise fail(f"{where}: description must be text")
    default_text = (default_raw if isinstance(default_raw, str) else f"{default_raw:g}") if default is not None else ""
    return RuleInput(name, unit, is_angle, description, default, default_text)


def input_problems(chosen: list[RuleSet], given: dict, unused_is_error: bool = True) -> list[tuple[str, str, str]]:
    """(key, expected, found) for each mistake in bridge.toml's [rules.inputs] against the rules
    of `chosen`: a built-in name, a value of the wrong kind, and (with `unused_is_error`) a name
    that no chosen rule declares, most likely a misspelling that would leave a default in force."""
    declared = {name: rule for rule_set in chosen for rule in rule_set.rules for name in rule.inputs}
    problems = []
    for name, value in given.items():
        key = f"rules.inputs.{name}"
        if name in NAMED_INPUTS:
            problems.append((key, "a name other than the built-in named inputs (docs/rules.md), which eurocheck computes itself", repr(name)))
        elif name not in declared:
            if unused_is_error:
                names = ", ".join(sorted(declared)) or "none"
                problems.append((key, f"a named input that a chosen rule declares ({names})", f"{name!r}, which no chosen rule uses"))
        else:
            refusing = [rule for rule_set in chosen for rule in rule_set.rules if name in rule.inputs and not rule.inputs[name].accepts(value)]
            if refusing:
                problems.append((key, f"{refusing[0].inputs[name].kind} (rule {refusing[0].id})", repr(value)))
    return problems


def _parse_table(fail, name: str, raw):
    if isinstance(raw, dict) and "curves" in raw:
        return _parse_chart(fail, name, raw)
    if not isinstance(raw, dict) or set(raw) - {"x_unit", "y_unit", "points"} or "points" not in raw:
        raise fail(f"table {name!r}: expected keys x_unit, y_unit and points")
    try:
        points = np.asarray(raw["points"], dtype=float)
        unit_from_text(raw.get("x_unit", "")), unit_from_text(raw.get("y_unit", ""))
    except (ValueError, TypeError, OverflowError) as exc:  # QuantityError is a ValueError
        raise fail(f"table {name!r}: {exc}") from None
    if points.ndim != 2 or points.shape[1] != 2 or points.shape[0] < 2 or np.any(np.diff(points[:, 0]) <= 0):
        raise fail(f"table {name!r}: points must be at least two [x, y] pairs with x increasing")
    if not np.all(np.isfinite(points)):
        raise fail(f"table {name!r}: expected finite numbers in points; found {points[~np.isfinite(points)][0]}")
    return expressions.Table(points[:, 0], points[:, 1], raw.get("x_unit", ""), raw.get("y_unit", ""))


def _parse_chart(fail, name: str, raw) -> expressions.Chart:
    """[rules.tables.NAME] with curve_unit, x_unit, y_unit and curves = [{at = z, points = [[x, y], ...]}, ...]."""
    if set(raw) - {"x_unit", "y_unit", "curve_unit", "curves"} or not isinstance(raw["curves"], list) or len(raw["curves"]) < 2:
        raise fail(f"chart {name!r}: expected keys x_unit, y_unit, curve_unit and at least two curves")
    z, curves = [], []
    for i, curve in enumerate(raw["curves"]):
        if not isinstance(curve, dict) or set(curve) != {"at", "points"}:
            raise fail(f"chart {name!r}: curve {i} needs exactly the keys 'at' and 'points'")
        at = curve["at"]
        if isinstance(at, bool) or not isinstance(at, (int, float)) or not np.isfinite(at):
            raise fail(f"chart {name!r}: curve {i}: expected 'at' a finite number in {raw.get('curve_unit', '')!r}; found {at!r}")
        z.append(float(at))
        curves.append(_parse_table(fail, f"{name}[{i}]", {"x_unit": raw.get("x_unit", ""), "y_unit": raw.get("y_unit", ""), "points": curve["points"]}))
    if np.any(np.diff(z) <= 0):
        raise fail(f"chart {name!r}: curves must be given in increasing 'at'")
    try:
        unit_from_text(raw.get("curve_unit", ""))
    except (ValueError, TypeError) as exc:  # QuantityError is a ValueError
        raise fail(f"chart {name!r}: {exc}") from None
    return expressions.Chart(np.array(z), tuple(curves), raw.get("curve_unit", ""), raw.get("y_unit", ""))
