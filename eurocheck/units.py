"""Units at the edges: parse quantity strings with pint, check dimensions, convert to SI."""

from __future__ import annotations

import importlib
import math
import sys
from dataclasses import dataclass


def _import_pint_without_dask():
    """Import pint without the Dask support it switches on whenever Dask is installed: that import
    costs 0.3 s of every command line's start-up (issue 12), and eurocheck never gives pint Dask
    arrays. A None in sys.modules makes importlib.util.find_spec report Dask missing."""
    if "pint" in sys.modules or "dask" in sys.modules:
        return
    sys.modules["dask"] = None
    try:
        importlib.import_module("pint")
    finally:
        del sys.modules["dask"]


_import_pint_without_dask()

import pint  # noqa: E402
from pint import pint_eval  # noqa: E402
from pint.util import string_preprocessor  # noqa: E402


def _unit_registry() -> pint.UnitRegistry:
    """pint's registry, its parsed definitions cached on disk (0.03 s instead of 0.2 s per start).

    The cache lives in the user's cache folder (eurocheck/pint); a folder that cannot be made or
    a cache file that cannot be read (read-only home, a file half written by a parallel run)
    falls back to parsing the definitions, which gives the same registry.
    """
    import platformdirs  # a dependency of pint

    try:
        return pint.UnitRegistry(cache_folder=platformdirs.user_cache_path("eurocheck", appauthor=False) / "pint")
    except Exception:  # noqa: BLE001 - any failure of the cache: the registry without it
        return pint.UnitRegistry()


ureg = _unit_registry()
ureg.formatter.default_format = "~P"


@dataclass(frozen=True)
class Kind:
    """A physical kind of quantity: its pint dimensionality, SI unit, name and an example."""

    name: str
    si_unit: str
    example: str

    @property
    def dimensionality(self):
        return ureg.Quantity(1.0, self.si_unit).dimensionality


LENGTH = Kind("a length", "m", "20 m")
MASS_PER_LENGTH = Kind("a mass per length", "kg/m", "15 t/m")
BENDING_STIFFNESS = Kind("a bending stiffness", "N*m^2", "65.1 GN*m^2")
FREQUENCY = Kind("a frequency", "Hz", "5 Hz")
SPEED = Kind("a speed", "m/s", "300 km/h")
ACCELERATION = Kind("an acceleration", "m/s^2", "3.5 m/s^2")
FORCE = Kind("a force", "N", "170 kN")
FORCE_PER_LENGTH = Kind("a force per length", "N/m", "80 kN/m")
RATIO = Kind("a dimensionless ratio", "dimensionless", "1 %")
STRESS = Kind("a stress", "Pa", "195 MPa")
MASS = Kind("a mass", "kg", "40 t")
STIFFNESS = Kind("a stiffness", "N/m", "1.2 MN/m")
DAMPING_COEFFICIENT = Kind("a damping coefficient", "N*s/m", "40 kN*s/m")
ROTARY_INERTIA = Kind("a mass moment of inertia", "kg*m^2", "2.0e6 kg*m^2")
SECTION_MODULUS = Kind("a section modulus", "m^3", "0.0922 m^3")
TORSIONAL_STIFFNESS = Kind("a torsional stiffness", "N*m^2", "1 GN*m^2")
ROTARY_INERTIA_PER_LENGTH = Kind("a mass moment of inertia per length", "kg*m^2/m", "60 t*m^2/m")

KINDS = {k.si_unit: k for k in (LENGTH, MASS_PER_LENGTH, BENDING_STIFFNESS, FREQUENCY, SPEED, ACCELERATION, FORCE, FORCE_PER_LENGTH, RATIO, STRESS, SECTION_MODULUS, MASS, STIFFNESS, DAMPING_COEFFICIENT, ROTARY_INERTIA)}


class QuantityError(ValueError):
    """A quantity string that is not of the expected kind; the message says what was found."""


#: Longest quantity or unit string accepted ('2.0e6 kg*m^2' is 12 characters).
MAX_QUANTITY_TEXT = 100
#: Largest magnitude of an exponent in a quantity or unit string ('m^2', 's**-2', '10**9 N').
MAX_UNIT_EXPONENT = 100


def guard_quantity_text(text: str) -> None:
    """Refuse, with QuantityError, a quantity or unit string whose parsing could run without bound.

    pint computes powers of integers exactly ('10**10**10 m' would run for ever), so before pint
    sees a string: at most MAX_QUANTITY_TEXT characters; every exponent a plain number (or one in
    parentheses, as pint writes 'm²') of magnitude at most MAX_UNIT_EXPONENT; no exponent of an
    exponent ('m**10**10', '(10**9)**9').
    """
    if len(text) > MAX_QUANTITY_TEXT:
        raise QuantityError(f"{text[:40]!r}... ({len(text)} characters; at most {MAX_QUANTITY_TEXT} are read as a quantity)")
    if "**" not in text and "^" not in text and not any(c in _SUPERSCRIPTS for c in text):
        return  # no exponent: nothing for pint to raise to a power
    try:
        tokens = [t.string for t in pint_eval.tokenizer(string_preprocessor(text)) if t.string]
    except Exception:  # noqa: BLE001 - tokenize raises TokenError, SyntaxError or IndentationError on broken text
        raise QuantityError(f"{text!r}, which does not parse as a quantity") from None
    groups = [False]  # per open parenthesis: whether it holds an exponent
    closed_with_exponent = False
    for i, token in enumerate(tokens):
        if token == "(":
            groups.append(False)
        elif token == ")" and len(groups) > 1:
            closed_with_exponent = groups.pop()
            groups[-1] = groups[-1] or closed_with_exponent
            continue
        elif token == "**":
            end = _exponent_end(text, tokens, i + 1)
            if (i > 0 and tokens[i - 1] == ")" and closed_with_exponent) or (end < len(tokens) and tokens[end] == "**"):
                raise QuantityError(f"{text!r}, which takes a power of a power (towers such as 10**10**10 or (10**9)**9 are not read)")
            groups[-1] = True
        closed_with_exponent = False


_SUPERSCRIPTS = "⁰¹²³⁴⁵⁶⁷⁸⁹⁻"


def _exponent_end(text: str, tokens: list[str], start: int) -> int:
    """Index after the exponent that begins at tokens[start]: [sign] NUMBER, or ( [sign] NUMBER )."""
    k = start
    parenthesised = k < len(tokens) and tokens[k] == "("
    k += parenthesised
    k += k < len(tokens) and tokens[k] in ("+", "-")
    number = tokens[k] if k < len(tokens) else ""
    try:
        value = float(number)
    except ValueError:
        raise QuantityError(f"{text!r}: an exponent must be a plain number such as 2 or -2") from None
    if not abs(value) <= MAX_UNIT_EXPONENT:
        raise QuantityError(f"{text!r}: the exponent {number} exceeds {MAX_UNIT_EXPONENT} in magnitude")
    k += 1
    if parenthesised:
        if k >= len(tokens) or tokens[k] != ")":
            raise QuantityError(f"{text!r}: an exponent must be a plain number such as 2 or -2")
        k += 1
    return k


def quantity_from_text(text: str, finite: bool = True) -> pint.Quantity:
    """`text` parsed by pint after guard_quantity_text, its magnitude a float.

    Raises QuantityError for every string pint cannot read (pint itself raises a dozen kinds,
    ZeroDivisionError for '1/0 m' among them), for an integer beyond the float range and, with
    `finite`, for a magnitude that is not finite ('nan m', '1e999 m').
    """
    if not isinstance(text, str):
        raise QuantityError(f"{text!r} ({type(text).__name__}, not a quantity string)")
    guard_quantity_text(text)
    try:
        quantity = ureg.Quantity(text.strip())
        if not isinstance(quantity, pint.Quantity):
            quantity = ureg.Quantity(quantity)
        magnitude = float(quantity.magnitude)
    except OverflowError:
        raise QuantityError(f"{text!r}, a number too large to compute") from None
    except Exception as exc:  # noqa: BLE001 - pint raises UndefinedUnitError, DefinitionSyntaxError, TokenError, AssertionError, ...
        detail = f" ({exc})" if str(exc) else ""
        raise QuantityError(f"{text!r}, which does not parse as a quantity{detail}") from None
    if finite and not math.isfinite(magnitude):
        raise QuantityError(f"{text!r}, which is not a finite number")
    return ureg.Quantity(magnitude, quantity.units)


def unit_from_text(text: str) -> pint.Unit:
    """The pint unit `text` names ('m/s^2', '' for a plain number), after guard_quantity_text;
    QuantityError where it is not a unit."""
    if not isinstance(text, str):
        raise QuantityError(f"{text!r} ({type(text).__name__}, not a unit string)")
    guard_quantity_text(text)
    try:
        return ureg.Unit(text)
    except Exception as exc:  # noqa: BLE001 - as in quantity_from_text
        raise QuantityError(f"{text!r}, which is not a unit ({exc})") from None


def describe_dimensionality(quantity: pint.Quantity) -> str:
    """Name the kind of a parsed quantity for error messages ('a mass', 'dimensionless', ...)."""
    for kind in KINDS.values():
        if quantity.dimensionality == kind.dimensionality:
            return kind.name
    named = {"[mass]": "a mass", "[time]": "a time", "[length] ** 2": "an area"}
    return named.get(str(quantity.dimensionality), f"dimension {quantity.dimensionality}")


def parse_quantity(text: object, kind: Kind) -> float:
    """The SI magnitude of `text` (e.g. "15 t/m") after checking it is `kind`.

    Raises QuantityError naming what was found when the text is not a string, does not parse,
    has no unit where one is needed, or has the wrong dimension.
    """
    if isinstance(text, bool) or not isinstance(text, str):
        hint = f"'{text} {ureg.Unit(kind.si_unit):~P}'" if isinstance(text, (int, float)) and not isinstance(text, bool) else f"'{kind.example}'"
        raise QuantityError(f"{text!r} ({type(text).__name__}, not a quantity string; write it with its unit, e.g. {hint})")
    quantity = quantity_from_text(text)
    if quantity.dimensionality != kind.dimensionality:
        if quantity.dimensionless and kind is not RATIO:
            raise QuantityError(f"{text!r}, a number without a unit")
        raise QuantityError(f"{text!r}, which is {describe_dimensionality(quantity)}")
    try:
        value = float(quantity.to(kind.si_unit).magnitude)
    except OverflowError:  # a float magnitude times a unit factor beyond the float range
        value = math.inf
    if not math.isfinite(value):
        raise QuantityError(f"{text!r}, which is not a finite number")
    return value


def format_quantity(value: float, unit: str, digits: int = 3) -> str:
    """'3.52 m/s²'-style text for the report and the terminal, `digits` significant figures."""
    q = ureg.Quantity(value, unit)
    return f"{_significant(q.magnitude, digits)} {q.units:~P}".strip()


#: Below this magnitude a number is written with an exponent: in fixed point 3 significant figures
#: of a round-off value (4.4e-15 kN of a lateral force on symmetric input) take 20 characters and
#: run over the report's next column.
EXPONENT_BELOW = 1e-4


def _significant(x: float, digits: int) -> str:
    if x == 0 or not math.isfinite(x):
        return f"{x:g}"
    if abs(x) < EXPONENT_BELOW:
        return f"{x:.{digits - 1}e}"
    decimals = max(0, digits - 1 - int(math.floor(math.log10(abs(x)))))
    return f"{x:.{decimals}f}"
