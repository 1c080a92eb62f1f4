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
