"""`divecore scan e5`: CSV output, the progress bar on stderr, errors as one line."""

import csv
import subprocess
import sys

import numpy as np
import pytest

import divecore
from divecore.cli import main


def test_scan_writes_csv(tmp_path, capsys):
    out = tmp_path / "scan.csv"
    assert main(["scan", "e5", "--from", "0", "--to", "0.1", "-n", "50", "--realistic", "--out", str(out),
                 "--progress"]) == 0
    captured = capsys.readouterr()
    assert "wrote 50 timings" in captured.out and "maximum E5" in captured.out
    assert "50/50 timings" in captured.err  # the progress bar, asked for (stderr is no terminal here)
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


def test_ctrl_c_stops_cleanly_and_keeps_what_was_done(tmp_path):
    import os
    import select
    import signal
    import time

    out = tmp_path / "partial.csv"
    n = 5_000_000  # many seconds of work on one thread: it is interrupted after the first progress report
    process = subprocess.Popen([sys.executable, "-m", "divecore", "scan", "e5", "--realistic", "-n", str(n), "--out",
                                str(out), "--threads", "1", "--progress"], stdout=subprocess.PIPE,
                               stderr=subprocess.PIPE)
    seen = b""
    deadline = time.monotonic() + 60
    try:
        while b"timings" not in seen and time.monotonic() < deadline:
            ready, _, _ = select.select([process.stderr], [], [], 1.0)
            if ready:
                seen += os.read(process.stderr.fileno(), 4096)
        assert b"timings" in seen, "no progress bar on stderr"
        process.send_signal(signal.SIGINT)
        stdout, stderr = process.communicate(timeout=60)
    finally:
        if process.poll() is None:
            process.kill()
            process.communicate()
    stderr = (seen + stderr).decode()
    assert process.returncode == 130, stderr  # as a tool that SIGINT ended
    assert "Traceback" not in stderr
    with out.open() as f:
        rows = list(csv.DictReader(f))
    assert 0 < len(rows) < n
    assert all(float(r["E5"]) > 0 for r in rows[:: max(1, len(rows) // 50)])
    # Said to be partial, with the count and the maximum over the timings done only.
    message = stdout.decode()
    assert f"interrupted: wrote {len(rows)} of {n} timings (partial" in message, message
    best = max(float(r["E5"]) for r in rows)
    assert f"maximum E5 = {best:.6f} J" in message and "over those" in message and "nan" not in message
