"""`divecore scan e5`: CSV output, the progress bar on stderr, errors as one line."""

import csv
import subprocess
import sys

import numpy as np
import pytest

import divecore
from divecore.__main__ import main


def test_scan_writes_csv(tmp_path, capsys):
    out = tmp_path / "scan.csv"
    assert main(["scan", "e5", "--from", "0", "--to", "0.1", "-n", "50", "--realistic", "--out", str(out)]) == 0
    captured = capsys.readouterr()
    assert "wrote 50 timings" in captured.out and "maximum E5" in captured.out
    assert "50/50 timings" in captured.err  # the progress bar
    with out.open() as f:
        rows = list(csv.DictReader(f))
    assert len(rows) == 50
    taus = np.array([float(r["tau3"]) for r in rows])
    e5 = np.array([float(r["E5"]) for r in rows])
    np.testing.assert_allclose(taus, np.linspace(0, 0.1, 50))
    # The CLI scans in chunks; every chunk tabulates at the same point, so the numbers are identical.
    np.testing.assert_array_equal(e5, divecore.scan_e5(taus).energy)


def test_scan_to_stdout_quiet(capsys):
    assert main(["scan", "e5", "-n", "3", "--quiet"]) == 0
    captured = capsys.readouterr()
    assert captured.err == ""
    lines = captured.out.strip().splitlines()
    assert lines[0] == "tau3,E5" and len(lines) == 4


@pytest.mark.parametrize(
    "argv, words",
    [
        (["-n", "0"], "-n"),
        (["--from", "0.2", "--to", "0.1"], "--to"),
        (["--from", "-1"], "--from"),
        (["--l", "0"], "--l"),
        (["--threads", "0"], "--threads"),
    ],
)
def test_scan_errors_are_one_line(argv, words):
    result = subprocess.run([sys.executable, "-m", "divecore", "scan", "e5", "--quiet", *argv], capture_output=True,
                            text=True)
    assert result.returncode != 0
    lines = result.stderr.strip().splitlines()
    assert len(lines) == 1 and words in lines[0] and "Traceback" not in result.stderr
