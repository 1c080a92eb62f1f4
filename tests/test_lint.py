"""Lint: every noqa in python/, tests/, bench/ and docs/ says why, after its codes and on its line
(``# noqa: E402 (after pytest.importorskip)``), and ruff, configured in pyproject.toml, passes there
(run when ruff is installed; CI installs it, .ci/run)."""

from __future__ import annotations

import importlib.util
import pathlib
import re
import shutil
import subprocess
import sys

import pytest

ROOT = pathlib.Path(__file__).resolve().parent.parent
PLACES = ["python", "tests", "bench", "docs"]
# written in pieces so that this file does not find itself
SUPPRESSION = re.compile("#" + r"\s*noqa\b", re.IGNORECASE)
WITH_REASON = re.compile("#" + r" noqa: [A-Z]+[0-9]+(?:, [A-Z]+[0-9]+)* \(\S.*\)")


def _sources() -> list[pathlib.Path]:
    return sorted(p for place in PLACES for suffix in ("*.py", "*.pyi") for p in (ROOT / place).rglob(suffix)
                  if "__pycache__" not in p.parts)


def test_the_sources_are_found():
    names = {p.relative_to(ROOT).as_posix() for p in _sources()}
    assert {"python/divecore/cli.py", "python/divecore/_core.pyi", "tests/test_lint.py", "bench/bench_scan.py",
            "docs/make_figures.py"} <= names


def test_every_noqa_says_why():
    bare = []
    for p in _sources():
        for number, line in enumerate(p.read_text(encoding="utf-8").splitlines(), 1):
            if SUPPRESSION.search(line) and not WITH_REASON.search(line):
                bare.append(f"{p.relative_to(ROOT)}:{number}: {line.strip()}")
    assert not bare, "a noqa without its codes and (reason):\n" + "\n".join(bare)


def test_the_reason_pattern():
    assert WITH_REASON.search("import x  " + "#" + " noqa: F401 (importing it registers the projection)")
    assert WITH_REASON.search("x  " + "#" + " noqa: E402, F401 (after pytest.importorskip)")
    for bare in (" noqa", " noqa: E402", " noqa: E402 ()", " noqa:E402 (why)", "noqa: E402 (why)"):
        line = "import x  #" + bare
        assert SUPPRESSION.search(line) and not WITH_REASON.search(line), line


def _ruff() -> list[str] | None:
    if importlib.util.find_spec("ruff") is not None:
        return [sys.executable, "-m", "ruff"]
    found = shutil.which("ruff")
    return [found] if found else None


def test_ruff_passes():
    ruff = _ruff()
    if ruff is None:
        pytest.skip("ruff is not installed (pip install ruff); CI installs it")
    run = subprocess.run([*ruff, "check", "--no-cache", *PLACES], cwd=ROOT, capture_output=True, text=True,
                         timeout=120)
    assert run.returncode == 0, run.stdout + run.stderr
