"""divecore.Table and divecore.Column: text alignment, the totals row, inf/None rendering, JSON-safe
dicts (numpy values, infinities), Markdown and CSV shapes, and the paper's kick-model tables as Tables."""

import csv
import dataclasses
import io
import json
import math

import numpy as np
import pytest

from divecore import Column, Table, kick_model


def strict_json(text):
    """json.loads that refuses NaN / Infinity / -Infinity (not JSON)."""

    def refuse(token):
        raise AssertionError(f"non-standard JSON constant {token} in output")

    return json.loads(text, parse_constant=refuse)


def read_csv(text):
    return list(csv.reader(io.StringIO(text)))


COLUMNS = [Column("name", "Name"), Column("x", "X", "m", ".2f"), Column("t", "T", "s", ".3f")]


def make_table(totals=True, notes=True, meta=True):
    rows = [
        {"name": "a", "x": 1.0, "t": math.inf},
        {"name": "bb", "x": np.float64(-22.5), "t": None},
        {"name": "ccc", "x": 3.14159, "t": np.float64(0.5)},
    ]
    return Table(
        title="demo table",
        columns=COLUMNS,
        rows=rows,
        totals={"x": 1.0 - 22.5 + 3.14159} if totals else None,
        meta={"l": np.float64(100.0), "coeffs": np.array([1.0, np.inf]), "n": np.int64(5),
              "nested": {"v": (np.float64(-np.inf), 2)}, "bad": float("nan")} if meta else {},
        notes=["note one", "note two"] if notes else [],
    )


def cells(line):
    return [c.strip() for c in line.split(" | ")]


# --------------------------------------------------------------------------------------------------
# Column


@pytest.mark.parametrize(
    "column, value, shown",
    [
        (Column("k", "K"), None, "-"),
        (Column("k", "K"), math.inf, "inf"),
        (Column("k", "K"), -math.inf, "-inf"),
        (Column("k", "K", format=".2f"), np.float64(np.inf), "inf"),
        (Column("k", "K", format=".2f"), 1.23456, "1.23"),
        (Column("k", "K", format=".2f"), np.float64(1.23456), "1.23"),  # numpy float64 is a float
        (Column("k", "K"), 3.14159, "3.142"),  # default .4g
        (Column("k", "K", format=".3e"), 12345.678, "1.235e+04"),
        (Column("k", "K", format="d"), 7, "7"),
        (Column("k", "K", format=".2f"), 7, "7"),  # ints print as they are
        (Column("k", "K"), "UU", "UU"),
        (Column("k", "K"), "sum:", "sum:"),
    ],
)
def test_column_show(column, value, shown):
    assert column.show(value) == shown


def test_column_defaults_and_frozen():
    c = Column("energy", "E_i")
    assert (c.key, c.heading, c.unit, c.format) == ("energy", "E_i", "", ".4g")
    with pytest.raises(dataclasses.FrozenInstanceError):
        c.key = "other"  # type: ignore[misc]


# --------------------------------------------------------------------------------------------------
# Sequence behaviour


def test_len_iter_getitem_column():
    t = make_table()
    assert len(t) == 3
    assert [r["name"] for r in t] == ["a", "bb", "ccc"]
    assert t[0] is t.rows[0] and t[-1]["name"] == "ccc"
    with pytest.raises(IndexError):
        t[3]
    assert t.column("name") == ["a", "bb", "ccc"]
    assert t.column("t")[1] is None and math.isinf(t.column("t")[0])
    assert t.column("missing") == [None, None, None]
    assert len(Table("empty", COLUMNS, [])) == 0


# --------------------------------------------------------------------------------------------------
# Text


def test_text_layout_alignment_and_totals():
    t = make_table()
    lines = t.to_text().split("\n")
    # title, rule, header, rule, 3 rows, rule, totals, rule, 2 notes
    assert len(lines) == 12
    assert lines[0] == "demo table"
    rule = lines[1]
    assert set(rule) == {"-"}
    assert lines[3] == lines[7] == lines[9] == rule
    assert cells(lines[2]) == ["Name", "X (m)", "T (s)"]
    body = [lines[4], lines[5], lines[6], lines[8]]
    # Every row of the grid is exactly as wide as the rules, with the separators in the same columns.
    for line in [lines[2]] + body:
        assert len(line) == len(rule), line
        assert [i for i, ch in enumerate(line) if ch == "|"] == [i for i, ch in enumerate(lines[2]) if ch == "|"]
    # Right alignment: each cell ends at its column's right edge (no trailing blanks inside a cell).
    for line in [lines[2]] + body:
        for raw in line.split(" | "):
            assert raw == raw.rstrip() or raw.strip() == ""
    assert cells(lines[4]) == ["a", "1.00", "inf"]
    assert cells(lines[5]) == ["bb", "-22.50", "-"]
    assert cells(lines[6]) == ["ccc", "3.14", "0.500"]
    assert cells(lines[8]) == ["sum:", "-18.36", ""]
    assert lines[10:] == ["note one", "note two"]
    assert str(t) == t.to_text()


def test_text_without_totals_or_notes():
    lines = make_table(totals=False, notes=False).to_text().split("\n")
    assert len(lines) == 8  # title, rule, header, rule, 3 rows, rule
    assert lines[-1] == lines[1] and "sum:" not in "\n".join(lines)


def test_text_totals_first_cell_kept_when_given():
    t = Table("t", COLUMNS, [{"name": "a", "x": 1.0, "t": 2.0}], totals={"name": "total", "t": 2.0})
    last = t.to_text().split("\n")[-2]
    assert cells(last) == ["total", "", "2.000"]


def test_text_wide_cells_widen_columns():
    t = Table("t", [Column("k", "K")], [{"k": "a-rather-long-value"}, {"k": "x"}])
    lines = t.to_text().split("\n")
    assert len(lines[1]) == len("a-rather-long-value")
    assert lines[4] == "a-rather-long-value" and lines[5] == " " * 18 + "x"


def test_text_of_empty_table():
    lines = Table("nothing", COLUMNS, []).to_text().split("\n")
    assert lines[0] == "nothing" and cells(lines[2]) == ["Name", "X (m)", "T (s)"]
    assert len(lines) == 5


# --------------------------------------------------------------------------------------------------
# dict / JSON


def test_to_dict_is_json_safe():
    t = make_table()
    d = t.to_dict()
    json.dumps(d, allow_nan=False)  # raises on inf / nan; numpy scalars would raise TypeError
    assert d["title"] == "demo table"
    assert d["columns"] == [
        {"key": "name", "heading": "Name", "unit": ""},
        {"key": "x", "heading": "X", "unit": "m"},
        {"key": "t", "heading": "T", "unit": "s"},
    ]
    assert d["rows"][0] == {"name": "a", "x": 1.0, "t": None}  # inf -> None
    assert d["rows"][1]["x"] == -22.5 and type(d["rows"][1]["x"]) is float
    assert d["rows"][1]["t"] is None
    assert type(d["rows"][2]["t"]) is float
    assert d["totals"] == {"x": pytest.approx(-18.35841)}
    assert d["notes"] == ["note one", "note two"]
    # meta at the top level, converted: numpy scalars and arrays to Python, inf / nan to None.
    assert d["l"] == 100.0 and type(d["l"]) is float
    assert d["n"] == 5 and type(d["n"]) is int
    assert d["coeffs"] == [1.0, None]
    assert d["nested"] == {"v": [None, 2]}
    assert d["bad"] is None
    # The table itself is untouched.
    assert math.isinf(t.rows[0]["t"]) and isinstance(t.meta["coeffs"], np.ndarray)


def test_to_dict_omits_empty_totals_and_notes():
    d = make_table(totals=False, notes=False, meta=False).to_dict()
    assert "totals" not in d and "notes" not in d
    assert set(d) == {"title", "columns", "rows"}


def test_to_json_round_trip_and_indent():
    t = make_table()
    text = t.to_json()
    assert strict_json(text) == t.to_dict()
    assert "\n" in text
    one_line = t.to_json(indent=None)
    assert "\n" not in one_line and strict_json(one_line) == t.to_dict()
    assert "Infinity" not in text and "NaN" not in text


# --------------------------------------------------------------------------------------------------
# Markdown and CSV


def test_markdown_shape():
    lines = make_table().to_markdown().split("\n")
    assert lines[0] == "**demo table**" and lines[1] == ""
    assert lines[2] == "| Name | X (m) | T (s) |"
    assert lines[3] == "|---|---|---|"
    assert lines[4:8] == ["| a | 1.00 | inf |", "| bb | -22.50 | - |", "| ccc | 3.14 | 0.500 |", "| sum: | -18.36 |  |"]
    assert lines[8:] == ["", "note one", "note two"]
    for line in lines[2:8]:
        assert line.count("|") == len(COLUMNS) + 1


def test_markdown_without_notes_ends_with_the_grid():
    lines = make_table(totals=False, notes=False).to_markdown().split("\n")
    assert len(lines) == 4 + 3 and lines[-1] == "| ccc | 3.14 | 0.500 |"


def test_csv_shape_and_values():
    text = make_table().to_csv()
    assert text.endswith("\n") and "\r" not in text
    rows = read_csv(text)
    assert rows[0] == ["name", "x", "t"]  # keys, not headings
    assert len(rows) == 1 + 3  # no totals row, no notes, no title
    assert rows[1] == ["a", "1.0", "inf"] and float(rows[1][2]) == math.inf
    assert rows[2] == ["bb", "-22.5", ""]  # None -> empty
    assert float(rows[3][1]) == 3.14159  # full precision, not the column's display format
    assert float(rows[3][2]) == 0.5


def test_csv_quotes_commas():
    t = Table("t", [Column("k", "K"), Column("v", "V")], [{"k": "a, b", "v": 'say "hi"'}])
    assert read_csv(t.to_csv())[1] == ["a, b", 'say "hi"']


# --------------------------------------------------------------------------------------------------
# format()


def test_format_dispatch():
    t = make_table()
    assert t.format("text") == t.to_text()
    assert t.format("markdown") == t.to_markdown()
    assert t.format("csv") == t.to_csv()
    assert t.format("json") == t.to_json()


@pytest.mark.parametrize("kind", ["bogus", "JSON", "", "md", "txt"])
def test_format_rejects_unknown(kind):
    with pytest.raises(ValueError, match="format"):
        make_table().format(kind)


# --------------------------------------------------------------------------------------------------
# The kick-model tables are Tables and export cleanly.


@pytest.fixture(scope="module")
def som2twi():
    return kick_model.som2twi()


@pytest.mark.parametrize("build, stages",
                         [(kick_model.five_stage, [1, 3, 5]), (kick_model.nine_stage, [1, 3, 5, 7, 9])])
def test_kick_model_dive_tables(build, stages):
    t = build(1.5, 5)
    assert isinstance(t, Table) and len(t) == len(stages)
    assert t.column("stage") == stages
    assert t.column("shape")[0] == t.column("shape")[-1] == "UU"
    assert math.isinf(t[0]["period"]) and math.isinf(t[-1]["period"])
    assert t.totals["somersaults"] == pytest.approx(1.5, abs=1e-12)
    assert t.totals["twists"] == pytest.approx(5, abs=1e-12)
    assert t.totals["time"] == pytest.approx(sum(t.column("time")), rel=1e-14)
    d = strict_json(t.to_json())
    assert d["rows"][0]["period"] is None and d["rows"][-1]["period"] is None
    assert (d["l"], d["m"], d["n"]) == (100.0, 1.5, 5)
    assert [c["key"] for c in d["columns"]] == [c.key for c in t.columns]
    assert d["rows"][0]["initial"] == [0.0, 100.0, 0.0]  # L_i(0) in full precision
    rows = read_csv(t.to_csv())
    assert rows[0] == [c.key for c in t.columns] and len(rows) == 1 + len(stages)
    assert [int(r[0]) for r in rows[1:]] == stages
    lines = t.to_text().split("\n")
    assert t.title in lines[0]
    sums = sum(1 for line in lines if line.lstrip().startswith("sum"))
    assert 1 <= sums <= lines.count("") + 1  # at most one per block of columns (a wide table splits)


def test_som2twi_table(som2twi):
    t = som2twi
    assert t.column("stage") == [1, 3, 5, 7, 9, 11]
    assert t.totals is None
    d = strict_json(t.to_json())
    assert "totals" not in d
    assert d["rows"][0]["period"] is None and d["rows"][0]["time"] is None
    assert d["rows"][-1]["initial"] == [0.0, 0.0, -100.0]
    assert len(d["L_R"]) == 3 and all(isinstance(x, float) for x in d["L_R"])
    rows = read_csv(t.to_csv())
    assert len(rows) == 7
    time = rows[0].index("time")
    assert rows[1][time] == "" and rows[-1][time] == ""
    assert all(float(r[time]) > 0 for r in rows[2:-1])
    md = [line for line in t.to_markdown().split("\n") if line.startswith("|")]
    assert len(md) == 2 + 6


def test_column_show_formats_numpy_float32():
    assert Column("k", "K", format=".2f").show(np.float32(1.23456)) == "1.23"
