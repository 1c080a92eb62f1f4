"""Tables: rows of named columns that print like the paper's and export to dict, JSON, Markdown and CSV."""

from __future__ import annotations

import csv
import io
import json
import math
import numbers
import re
import textwrap
from collections.abc import Iterator, Mapping, Sequence
from dataclasses import dataclass, field
from typing import Any

from . import _checks

__all__ = ["Column", "Table", "counted"]

#: the widest line of a text table (a terminal's 100 columns): wider tables split their columns
TEXT_WIDTH = 100


def counted(count: Any, noun: str) -> str:
    """'1 twist', '5 twists', '1.5 somersaults': the noun singular for exactly 1 (`noun` is singular)."""
    number = format(count, "g") if isinstance(count, float) else str(count)
    return f"{number} {noun}{'' if count == 1 else 's'}"


def _resolution(spec: str, scale: float) -> float:
    """Half a unit of the last digit shown by format `spec` in a column whose largest value is
    `scale`: smaller values print as 0."""
    match = re.search(r"\.(\d+)([a-zA-Z%]?)$", spec)
    if match is None:
        return 0.0
    digits, kind = int(match.group(1)), match.group(2)
    if kind in ("f", "F"):
        return 0.5 * 10.0**-digits
    if kind == "%":
        return 0.5 * 10.0 ** (-digits - 2)
    if kind in ("e", "E"):
        digits += 1
    if not (scale > 0 and math.isfinite(scale)):
        return 0.0
    return 0.5 * 10.0 ** (math.floor(math.log10(scale)) - max(digits, 1) + 1)


_NEGATIVE_ZERO = re.compile(r"-[0.]+(?:[eE][+-]?\d+)?%?")


def shown_number(value: float, spec: str, scale: float | None = None) -> str:
    """format(value, spec), with values below the displayed precision (of a column whose largest
    value is `scale`, else of the value itself) as 0, and never '-0.00'."""
    if math.isinf(value):
        return "inf" if value > 0 else "-inf"
    if abs(value) < _resolution(spec, abs(value) if scale is None else scale):
        value = 0.0
    text = format(value, spec)
    return text[1:] if _NEGATIVE_ZERO.fullmatch(text) else text


@dataclass(frozen=True)
class Column:
    """A column: its key (in rows and JSON), its printed heading, a unit and a number format."""

    key: str
    heading: str
    unit: str = ""
    format: str = ".4g"

    def show(self, value: Any, scale: float | None = None) -> str:
        """The value as printed; with `scale` (the column's largest magnitude) values below the
        column's displayed precision print as 0."""
        if value is None:
            return "-"
        if isinstance(value, numbers.Real) and not isinstance(value, numbers.Integral):
            return shown_number(float(value), self.format, scale)
        return str(value)


def _plain(value: Any) -> Any:
    """JSON-safe: numpy scalars and arrays to Python, infinities to None."""
    if hasattr(value, "tolist"):
        value = value.tolist()
    if isinstance(value, float) and not math.isfinite(value):
        return None
    if isinstance(value, (list, tuple)):
        return [_plain(v) for v in value]
    if isinstance(value, dict):
        return {k: _plain(v) for k, v in value.items()}
    return value


@dataclass
class Table:
    """A titled table. Rows are mappings from column keys to values; `totals` is an optional last
    row (e.g. tab:513XD's sums); `meta` holds the table's scalar parameters (l, m, n, ...); the first
    `key_columns` (e.g. Stage, Shape) are repeated in every block when a wide text table splits."""

    title: str
    columns: Sequence[Column]
    rows: Sequence[Mapping[str, Any]]
    totals: Mapping[str, Any] | None = None
    meta: dict[str, Any] = field(default_factory=dict)
    notes: list[str] = field(default_factory=list)
    key_columns: int = 1

    def __len__(self) -> int:
        return len(self.rows)

    def __iter__(self) -> Iterator[Mapping[str, Any]]:
        return iter(self.rows)

    def __getitem__(self, index: int) -> Mapping[str, Any]:
        return self.rows[index]

    def column(self, key: str) -> list[Any]:
        """All values of one column, in row order."""
        return [row.get(key) for row in self.rows]

    def to_dict(self) -> dict[str, Any]:
        out: dict[str, Any] = {**_plain(self.meta), "title": self.title}
        out["columns"] = [{"key": c.key, "heading": c.heading, "unit": c.unit} for c in self.columns]
        out["rows"] = [_plain(dict(r)) for r in self.rows]
        if self.totals is not None:
            out["totals"] = _plain(dict(self.totals))
        if self.notes:
            out["notes"] = list(self.notes)
        return out

    def to_json(self, indent: int | None = 2) -> str:
        """The table as JSON; `indent` is None (one line) or 0..64 spaces."""
        return json.dumps(self.to_dict(), indent=_checks.indent(indent))

    def _scales(self) -> list[float | None]:
        """Each column's largest finite magnitude (None without real numbers)."""
        scales = []
        for c in self.columns:
            values = [r.get(c.key) for r in self.rows] + ([self.totals.get(c.key)] if self.totals else [])
            reals = [abs(float(v)) for v in values if isinstance(v, numbers.Real) and not isinstance(v, bool)
                     and math.isfinite(float(v))]
            scales.append(max(reals) if reals else None)
        return scales

    def _cells(self) -> tuple[list[str], list[list[str]]]:
        headings = [c.heading + (f" ({c.unit})" if c.unit else "") for c in self.columns]
        scales = self._scales()
        body = [[c.show(r.get(c.key), s) for c, s in zip(self.columns, scales)] for r in self.rows]
        if self.totals is not None:
            body.append([c.show(self.totals.get(c.key, ""), s) if c.key in self.totals else ""
                         for c, s in zip(self.columns, scales)])
            body[-1][0] = body[-1][0] or "sum:"
        return headings, body

    def _block(self, headers: list[list[str]], body: list[list[str]], columns: list[int]) -> list[str]:
        """The grid of some columns: header lines, rule, rows (the totals after a rule)."""
        widths = [max([len(h[k]) for h in headers] + [len(row[k]) for row in body]) for k in columns]
        rule = "-" * (sum(widths) + 3 * (len(widths) - 1))
        lines = [rule] + [" | ".join(h[k].rjust(w) for k, w in zip(columns, widths)) for h in headers] + [rule]
        for n, row in enumerate(body):
            if self.totals is not None and n == len(body) - 1:
                if not any(row[k] for k in columns[self.key_columns:]):
                    break  # no totals in these columns
                lines.append(rule)
            lines.append(" | ".join(row[k].rjust(w) for k, w in zip(columns, widths)))
        return lines + [rule]

    def to_text(self, width: int = TEXT_WIDTH) -> str:
        """The table as text. A table wider than `width` characters prints its headings over two
        lines (heading, then unit) and, if still too wide, in blocks of columns that fit, each
        repeating the first `key_columns` (e.g. Stage, Shape); notes wrap at `width`."""
        headings, body = self._cells()
        every = list(range(len(self.columns)))
        lines = [self.title]
        grid = self._block([headings], body, every)
        if max(map(len, grid)) > width:
            units = [f"({c.unit})" if c.unit else "" for c in self.columns]
            headers = [[c.heading for c in self.columns], units] if any(units) else [headings]
            keys = every[: self.key_columns]
            blocks: list[list[int]] = []
            for k in every[self.key_columns:]:
                if blocks and max(map(len, self._block(headers, body, blocks[-1] + [k]))) <= width:
                    blocks[-1].append(k)
                else:
                    blocks.append(keys + [k])
            grid = []
            for n, block in enumerate(blocks or [every]):
                grid += ([""] if n else []) + self._block(headers, body, block)
        lines += grid
        for note in self.notes:
            lines += textwrap.wrap(note, width, break_long_words=False, break_on_hyphens=False) or [""]
        return "\n".join(lines)

    def to_markdown(self) -> str:
        headings, body = self._cells()
        lines = [f"**{self.title}**", "", "| " + " | ".join(headings) + " |", "|" + "---|" * len(headings)]
        lines += ["| " + " | ".join(row) + " |" for row in body]
        if self.notes:
            lines += [""] + self.notes
        return "\n".join(lines)

    def to_csv(self) -> str:
        out = io.StringIO()
        writer = csv.writer(out, lineterminator="\n")
        writer.writerow([c.key for c in self.columns])
        for r in self.rows:
            writer.writerow(["" if r.get(c.key) is None else r.get(c.key) for c in self.columns])
        return out.getvalue()

    def format(self, kind: str) -> str:
        """The table as 'text', 'markdown', 'csv' or 'json'."""
        formats = {"text": self.to_text, "markdown": self.to_markdown, "csv": self.to_csv, "json": self.to_json}
        if kind not in formats:
            raise ValueError(f"format = {kind!r} is not one of text, markdown, csv, json")
        return formats[kind]()

    def __str__(self) -> str:
        return self.to_text()
