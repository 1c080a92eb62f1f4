"""Tables: rows of named columns that print like the paper's and export to dict, JSON, Markdown and CSV."""

from __future__ import annotations

import csv
import io
import json
import math
import numbers
from collections.abc import Iterator, Mapping, Sequence
from dataclasses import dataclass, field
from typing import Any

from . import _checks

__all__ = ["Column", "Table", "counted"]


def counted(count: Any, noun: str) -> str:
    """'1 twist', '5 twists', '1.5 somersaults': the noun singular for exactly 1 (`noun` is singular)."""
    number = format(count, "g") if isinstance(count, float) else str(count)
    return f"{number} {noun}{'' if count == 1 else 's'}"


@dataclass(frozen=True)
class Column:
    """A column: its key (in rows and JSON), its printed heading, a unit and a number format."""

    key: str
    heading: str
    unit: str = ""
    format: str = ".4g"

    def show(self, value: Any) -> str:
        if value is None:
            return "-"
        if isinstance(value, numbers.Real) and not isinstance(value, numbers.Integral):
            value = float(value)
            if math.isinf(value):
                return "inf" if value > 0 else "-inf"
            return format(value, self.format)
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
    row (e.g. tab:513XD's sums); `meta` holds the table's scalar parameters (l, m, n, ...)."""

    title: str
    columns: Sequence[Column]
    rows: list[Mapping[str, Any]]
    totals: Mapping[str, Any] | None = None
    meta: dict[str, Any] = field(default_factory=dict)
    notes: list[str] = field(default_factory=list)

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

    def _cells(self) -> tuple[list[str], list[list[str]]]:
        headings = [c.heading + (f" ({c.unit})" if c.unit else "") for c in self.columns]
        body = [[c.show(r.get(c.key)) for c in self.columns] for r in self.rows]
        if self.totals is not None:
            body.append([c.show(self.totals.get(c.key, "")) if c.key in self.totals else "" for c in self.columns])
            body[-1][0] = body[-1][0] or "sum:"
        return headings, body

    def to_text(self) -> str:
        headings, body = self._cells()
        widths = [max(len(h), *(len(row[k]) for row in body)) if body else len(h) for k, h in enumerate(headings)]
        rule = "-" * (sum(widths) + 3 * (len(widths) - 1))
        lines = [self.title, rule, " | ".join(h.rjust(w) for h, w in zip(headings, widths)), rule]
        for k, row in enumerate(body):
            if self.totals is not None and k == len(body) - 1:
                lines.append(rule)
            lines.append(" | ".join(cell.rjust(w) for cell, w in zip(row, widths)))
        lines.append(rule)
        lines.extend(self.notes)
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
