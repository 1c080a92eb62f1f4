"""The command line's manners: a closed pipe, the progress bar off a terminal, Ctrl-C, output files
written whole or not at all, text tables within 100 columns, singular for 1, refusals that say what
would work, a warning for a dive longer than any real flight, and solids' dimensions out of range."""

import contextlib
import io
import json
import math
import os
import re
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

import divecore
from divecore.body import solids
from divecore.cli import main


def call(*argv):
    """main(argv) -> (exit status, stdout, stderr)."""
    out, err = io.StringIO(), io.StringIO()
    with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
        try:
            status = main(list(argv))
        except SystemExit as exit_:
            status = 0 if exit_.code is None else exit_.code
    return status, out.getvalue(), err.getvalue()


def divecore_command(*argv):
    return [sys.executable, "-m", "divecore", *argv]


# --------------------------------------------------------------------------------------------------
# 5. text tables within 100 columns, no noise where 0 is meant

TEXT_FORMS = [
    ["table", "five-stage"], ["table", "nine-stage"], ["table", "som2twi"],
    ["table", "five-stage", "--somersaults", "1", "--twists", "1"], ["table", "nine-stage", "--twists", "12"],
    ["table", "nine-stage", "--somersaults", "2.5", "--twists", "7", "--l", "37.5"], ["table", "som2twi", "--l", "37.5"],
    ["table", "nine-stage", "--format", "markdown"], ["table", "som2twi", "--format", "markdown"],
    ["dive", "513XD"], ["dive", "5132D"], ["dive", "5172D"], ["dive", "513XD", "--format", "markdown"],
]
TINY = re.compile(r"(?<![\w.])-?\d(?:\.\d+)?e-(?:0*[5-9]|\d\d+)\b")  # 3.51341e-14 and the like


@pytest.mark.parametrize("argv", TEXT_FORMS, ids=[" ".join(a) for a in TEXT_FORMS])
def test_text_tables_fit_and_show_no_noise(argv):
    status, out, err = call(*argv)
    assert status == 0, err
    lines = out.splitlines()
    if "markdown" not in argv:
        assert max(map(len, lines)) <= 100, max(lines, key=len)
    assert not TINY.search(out), TINY.search(out).group()
    assert not re.search(r"(?<![\w.])-0(?:\.0+)?(?![\d.e])", out), "a negative zero"


def test_every_kick_table_keeps_its_columns_and_rows():
    status, out, _ = call("table", "nine-stage")
    for heading in ("E_i", "T_i", "Somersault rate", "Twist rate", "tau_i", "m_i", "n_i", "L_i(0)", "Orbit L_i(t)"):
        assert heading in out
    stage_rows = [line for line in out.splitlines() if re.match(r"\s+[1-9] \|", line)]
    assert len(stage_rows) == 2 * 5  # every stage in each block of columns


def test_dive_513XD_is_the_readme_block():
    readme = Path(divecore.__file__).resolve().parents[2] / "README.md"
    text = readme.read_text(encoding="utf-8")
    block = text[text.index("$ divecore dive 513XD\n") + len("$ divecore dive 513XD\n"):]
    block = block[:block.index("```")]
    status, out, _ = call("dive", "513XD")
    assert out == block


def test_column_shows_values_below_its_precision_as_zero():
    from divecore.tables import Column, Table

    column = Column("x", "x", format=".6g")
    assert column.show(3.51341e-14, 98.923) == "0" and column.show(3.51341e-14) == "3.51341e-14"
    assert Column("x", "x", format=".2f").show(-1e-12) == "0.00"
    table = Table("t", [Column("x", "x", format=".6g")], [{"x": 100.0}, {"x": -7.8e-14}, {"x": 1e-3}])
    assert [line.strip() for line in table.to_text().splitlines()[4:7]] == ["100", "0", "0.001"]


# --------------------------------------------------------------------------------------------------
# 6. singular for 1


@pytest.mark.parametrize("argv", [["dive", "--somersaults", "1", "--twists", "1"],
                                  ["table", "five-stage", "--somersaults", "1", "--twists", "1"],
                                  ["table", "nine-stage", "--somersaults", "1.5", "--twists", "1"]])
def test_singular_in_titles(argv):
    status, out, err = call(*argv)
    assert status == 0, err
    assert not re.search(r"(?<![\d.])1 (twists|somersaults)\b", out), out.splitlines()[0]
    assert re.search(r"(?<![\d.])1 (twist|somersault)\b", out.splitlines()[0])


def test_singular_in_refusals():
    with pytest.raises(divecore.DiveImpossible) as error:
        divecore.build_dive(1, 5, l=150)
    assert str(error.value).startswith("1 somersault is fewer than")
    from divecore import kick_model

    with pytest.raises(divecore.DiveImpossible) as error:
        kick_model.five_stage(1, 4)
    assert "1 somersault:" in str(error.value) or "1 somersault is" in str(error.value)
    assert not re.search(r"(?<![\d.])1 (twists|somersaults)\b", str(error.value))
    fina = divecore.fina.parse_code("5122D")
    assert fina.describe() == "5122D: forward 1 somersault with 1 twist, free position"
    assert "1 twist," in repr(divecore.build_dive(1.5, 1))


# --------------------------------------------------------------------------------------------------
# 8. a dive longer than any real flight says so


def test_long_dive_warns():
    status, out, err = call("dive", "5172D")
    assert status == 0 and err == ""
    assert "warning: 4.4755 s in the air" in out and "10 m platform" in out
    data = json.loads(call("dive", "5172D", "--format", "json")[1])
    assert len(data["warnings"]) == 1 and "10 m platform" in data["warnings"][0]
    dive = divecore.dive_from_code("5172D")
    assert dive.total_time > divecore.dives.FLIGHT_TIME_LIMIT and dive.warnings == data["warnings"]


def test_the_513XD_has_no_warning():
    dive = divecore.dive_from_code("513XD")
    assert dive.warnings == [] and json.loads(dive.to_json())["warnings"] == []
    assert "warning" not in call("dive", "513XD")[1]


def test_flight_time_limit_is_a_10m_platform_flight():
    g, H = 9.81, 11.0
    flights = [(v + math.sqrt(v * v + 2 * g * H)) / g for v in (3.0, 4.0)]
    assert 1.8 < flights[0] < flights[1] <= divecore.dives.FLIGHT_TIME_LIMIT < 2.05
