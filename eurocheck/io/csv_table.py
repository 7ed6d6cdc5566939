"""CSV tables whose column headers carry their units, read through pint.

A header such as `offset [m]` or `load [kN]` names the column and its unit; every value of the
column is converted to SI on reading. Lines starting with '#' are comments (sources, notes).
A UTF-8 byte-order mark (Windows editors, Excel) is accepted.

The table must be rectangular and strict: every column named once, every row as many cells as
the header, every cell a plain decimal number (`12`, `-0.5`, `2.5e3`), finite after conversion.
A header unit is names of units with small whole exponents (`kN*m^2`, `t/m`, `1/s`, `m²`), no
numbers as factors. Files above MAX_BYTES (50 MB) or MAX_ROWS (500 000 rows of values) are
refused before they are parsed; a caller may set a lower row limit (a train: its axle count).
Mistakes raise InputError naming the file, the line and the column; a message quotes at most a
short escaped excerpt of the file (EXCERPT_CHARACTERS), never a whole line of it.
"""

from __future__ import annotations

import csv
import math
import os
import re
import stat
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from eurocheck.errors import InputError, Problem
from eurocheck.units import Kind, describe_dimensionality, ureg

#: largest file read [bytes]: a modes file of 100 modes at 2000 positions is about 16 MB
MAX_BYTES = 50_000_000
#: most rows of values below the header
MAX_ROWS = 500_000
#: longest quotation of the file's text in a message [characters of its repr]
EXCERPT_CHARACTERS = 60
#: longest header cell and longest unit text read [characters]
_MAX_HEADER_CELL = 100
_MAX_UNIT_TEXT = 40

_HEADER = re.compile(r"([A-Za-z_][A-Za-z0-9_ ]*?)\s*(?:\[(.*)\])?")
_NUMBER = re.compile(r"[+-]?(?:[0-9]+\.?[0-9]*|\.[0-9]+)(?:[eE][+-]?[0-9]{1,4})?")
# a unit: names with optional small whole exponents, joined by * / · or spaces, one level of
# parentheses; no numbers except a leading 1 (1/s), so no scaling factors and no exponent towers
_NAME = r"(?:[^\W\d_]\w{0,29}|%|°)"
_POWER = r"(?:(?:\^|\*\*)\s*-?\d{1,2}|[²³])?"
_FACTOR = rf"(?:{_NAME}{_POWER}|1)"
_JOIN = r"(?:\s*[*/·]\s*|\s+)"
_GROUP = rf"(?:{_FACTOR}|\(\s*{_FACTOR}(?:{_JOIN}{_FACTOR})*\s*\){_POWER})"
_UNIT = re.compile(rf"{_GROUP}(?:{_JOIN}{_GROUP})*")


@dataclass(frozen=True)
class Column:
    """A column the reader expects: its name, kind, and whether it may be absent."""

    name: str
    kind: Kind
    required: bool = True


@dataclass(frozen=True)
class Table:
    path: Path
    columns: dict[str, np.ndarray]  # SI values
    comments: tuple[str, ...]
    lines: np.ndarray  # file line number of each row


class UnitTextError(ValueError):
    """A unit text that is not a plain unit of the expected kind; the message says what it is."""


def excerpt(text: str, limit: int = EXCERPT_CHARACTERS) -> str:
    """`text` quoted and escaped (repr), cut to `limit` characters: safe to print from any file."""
    quoted = repr(text)
    if len(quoted) <= limit:
        return quoted
    cut = limit - 5
    while len(quoted := repr(text[:cut])) > limit - 3:  # escapes make the repr longer than the text
        cut -= 1
    return quoted + "..."


def unit_factor(unit_text: str, kind: Kind) -> float:
    """The factor from `unit_text` to the SI unit of `kind` [SI per unit]; '' and '-' are no unit.

    Raises UnitTextError, whose message names what was found, for a text that is not a plain unit
    (checked before pint sees it, so no exponent tower or huge number is ever evaluated), not of
    the kind, or whose factor is not a finite positive number.
    """
    text = unit_text.strip()
    if text in ("", "-"):
        text = "dimensionless"
    if len(text) > _MAX_UNIT_TEXT or _UNIT.fullmatch(text) is None:
        raise UnitTextError(f"{excerpt(text)}, which is not a unit (names such as kN, m^2, t/m; no numbers, no exponents of exponents)")
    try:
        unit = ureg.Quantity(1.0, text)
    except Exception:  # noqa: BLE001 - pint's parser raises many kinds (AssertionError, TokenError, ...) for one cause
        raise UnitTextError(f"[{text}], which pint does not read as a unit") from None
    if unit.dimensionality != kind.dimensionality:
        raise UnitTextError(f"[{text}], {describe_dimensionality(unit)}")
    factor = float(unit.to(kind.si_unit).magnitude)
    if not (math.isfinite(factor) and factor > 0):
        raise UnitTextError(f"[{text}], whose factor to {kind.si_unit} is {factor:g}")
    return factor


def plain_number(cell: str) -> float | None:
    """The value of a plain decimal number ('12', '-0.5', '2.5e3'), else None; no 'inf', 'nan', '1_000'."""
    text = cell.strip()
    if len(text) > 40 or _NUMBER.fullmatch(text) is None:
        return None
    return float(text)


def read_table(path: Path, expected: list[Column], key: str, *, max_rows: int = MAX_ROWS, rows_are: str = "rows of values") -> Table:
    """Read `path`; `key` is the bridge.toml key that named it (for error messages).

    `max_rows` caps the rows below the header, `rows_are` names them in that message.
    """
    name = str(path)

    def fail(expected_text: str, found: str):
        raise InputError([Problem(name, key, expected_text, found)])

    text = _read_text(path, key)
    if "\x00" in text:
        fail("a CSV text table", f"binary content (a NUL byte on line {text[: text.index(chr(0))].count(chr(10)) + 1})")
    comments, rows, numbers = _split_lines(text, max_rows, rows_are, fail)
    if not rows:
        fail(f"a header line naming the columns with units, e.g. '{_example(expected)}'", "no header and no rows")
    try:
        reader = list(csv.reader(rows, skipinitialspace=True))
    except csv.Error as exc:
        fail("a CSV table", f"{exc} near line {numbers[0]}")
    found = _header(reader[0], numbers[0], expected, fail)
    width = len(reader[0])
    for row, number, line in zip(reader[1:], numbers[1:], rows[1:]):
        if len(row) != width:
            more = "more" if len(row) > width else "fewer"
            fail(f"rows of {width} cells, as many as the header's columns", f"{len(row)} cell{'s' * (len(row) != 1)} ({more}) on line {number}: {excerpt(line)}")
    problems: list[Problem] = []
    columns: dict[str, np.ndarray] = {}
    for column in expected:
        if column.name not in found:
            if column.required:
                problems.append(Problem(name, key, f"a column '{column.name} [{column.kind.si_unit}]' ({column.kind.name})", f"no such column on line {numbers[0]}"))
            continue
        index, unit_text = found[column.name]
        try:
            factor = unit_factor(unit_text, column.kind)
        except UnitTextError as exc:
            problems.append(Problem(name, key, f"column '{column.name}' in a unit of {column.kind.name} (e.g. [{column.kind.si_unit}])", f"{exc}, on line {numbers[0]}"))
            continue
        values = _column_values(reader[1:], numbers[1:], index, factor)
        if isinstance(values, str):
            problems.append(Problem(name, key, f"a number in column '{column.name}' (finite, plain decimal such as 12.5 or 1.2e3)", values))
            continue
        columns[column.name] = values
    if problems:
        raise InputError(problems)
    if len(reader) < 2:
        fail("at least one row of values below the header", "only the header")
    return Table(path, columns, tuple(comments), np.array(numbers[1:]))


def _example(expected: list[Column]) -> str:
    return ", ".join(f"{c.name} [{c.kind.si_unit}]" for c in expected if c.required)


def _split_lines(text: str, max_rows: int, rows_are: str, fail) -> tuple[list[str], list[str], list[int]]:
    """Comments, table lines (header first) and their line numbers; stops past `max_rows` rows."""
    comments, rows, numbers = [], [], []
    for number, line in enumerate(text.splitlines(), start=1):
        stripped = line.strip()
        if not stripped:
            continue
        if stripped.startswith("#"):
            comments.append(stripped.lstrip("#").strip())
            continue
        if len(rows) > max_rows:  # the header and max_rows rows are in
            fail(f"at most {max_rows} {rows_are} below the header", f"more than {max_rows} (line {number})")
        rows.append(line)
        numbers.append(number)
    return comments, rows, numbers


def _read_text(path: Path, key: str) -> str:
    """The file's text, after checking it is a regular file of at most MAX_BYTES."""
    name = str(path)
    try:
        # non-blocking open, then fstat: a pipe or a device is refused, never waited on or read
        with open(os.open(path, os.O_RDONLY | os.O_NONBLOCK), "rb") as handle:
            info = os.fstat(handle.fileno())
            if not stat.S_ISREG(info.st_mode):
                raise InputError([Problem(name, key, "a CSV file", "not a regular file (a folder, a device or a pipe)")])
            if info.st_size > MAX_BYTES:
                raise InputError([Problem(name, key, f"a CSV file of at most {MAX_BYTES // 1_000_000} MB", f"{info.st_size / 1e6:.0f} MB")])
            data = handle.read(MAX_BYTES + 1)
    except IsADirectoryError:
        raise InputError([Problem(name, key, "a CSV file", "not a regular file (a folder, a device or a pipe)")]) from None
    except OSError as exc:
        raise InputError([Problem(name, key, "a readable UTF-8 CSV file", str(exc.strerror or exc.__class__.__name__))]) from None
    if len(data) > MAX_BYTES:  # a file that grew, or one whose size stat does not tell (/proc)
        raise InputError([Problem(name, key, f"a CSV file of at most {MAX_BYTES // 1_000_000} MB", "more")])
    try:
        return data.decode("utf-8-sig")
    except UnicodeDecodeError as exc:
        line = data[: exc.start].count(b"\n") + 1
        raise InputError([Problem(name, key, "a UTF-8 CSV text file", f"bytes that are not UTF-8 text (byte 0x{data[exc.start]:02x} on line {line})")]) from None


def _header(cells: list[str], line: int, expected: list[Column], fail) -> dict[str, tuple[int, str]]:
    """Column name -> (index, unit text) of the header row; refuses unknown and repeated names."""
    known = {c.name for c in expected}
    example = _example(expected)
    parsed = []
    for cell in cells:
        match = _HEADER.fullmatch(cell.strip()) if len(cell) <= _MAX_HEADER_CELL else None
        parsed.append(None if match is None else (match.group(1).strip(), (match.group(2) or "").strip()))
    if not any(p is not None and p[0] in known for p in parsed):
        fail(f"a header row naming the columns with units, e.g. '{example}'", f"line {line} names none of them: {excerpt(','.join(cells))}")
    found: dict[str, tuple[int, str]] = {}
    for i, (cell, entry) in enumerate(zip(cells, parsed)):
        if entry is None:
            fail(f"column headers such as '{expected[0].name} [{expected[0].kind.si_unit}]'", f"{excerpt(cell.strip())} (column {i + 1}) on line {line}")
        column, unit_text = entry
        if column not in known:
            fail(f"columns among {', '.join(sorted(known))}", f"unknown column {excerpt(column)} (column {i + 1}) on line {line}")
        if column in found:
            first = found[column][0]
            fail("each column named once", f"column '{column}' twice, columns {first + 1} and {i + 1} on line {line}: {excerpt(cells[first].strip(), 30)} and {excerpt(cell.strip(), 30)}")
        found[column] = (i, unit_text)
    return found


def _column_values(rows: list[list[str]], numbers: list[int], index: int, factor: float) -> np.ndarray | str:
    """The column's SI values, or the 'found' text of its first bad cell."""
    values = np.empty(len(rows))
    for i, (row, number) in enumerate(zip(rows, numbers)):
        value = plain_number(row[index])
        if value is None:
            return f"{excerpt(row[index].strip())} on line {number}"
        values[i] = value * factor
        if not math.isfinite(values[i]):
            return f"{excerpt(row[index].strip())} on line {number}, not finite" + (" after conversion to SI" if math.isfinite(value) else "")
    return values


def positions_problem(x: np.ndarray, path: Path, key: str) -> Problem | None:
    """The problem with a profile's positions x [m] (read from `path` for `key`), None when they
    are strictly ascending over at least two rows (a profile needs a length to lie along)."""
    if x.size >= 2 and np.all(np.diff(x) > 0.0):
        return None
    return Problem(str(path), key, "positions x strictly ascending, at least two rows", f"{x.size} row(s)" + (", not ascending" if x.size >= 2 else ""))
