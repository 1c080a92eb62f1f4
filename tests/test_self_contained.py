"""The repository documents itself: no file in it points to a document outside it or to an issue
tracker's numbers; the documents it points to are in it."""

from __future__ import annotations

import pathlib
import re

import pytest

ROOT = pathlib.Path(__file__).resolve().parent.parent
PLACES = ["README.md", "CMakeLists.txt", "pyproject.toml", ".ci", "bench", "cmake", "cpp", "docs", "python", "tests"]
SUFFIXES = {".py", ".pyi", ".hpp", ".cpp", ".md", ".txt", ".toml", ".cmake", ".in", ".json", ""}
# written in pieces so that this file does not find itself
FORBIDDEN = {
    "a notes file outside the repository": re.compile("NOTES" + r"\.md"),
    "an issue number": re.compile(r"\b[Ii]ssue" + r" #\d+"),
    "the specification's folder": re.compile(r"\.\./" + r"shared|\bshared/(paper|data)"),
}


def _files() -> list[pathlib.Path]:
    out = []
    for place in PLACES:
        path = ROOT / place
        candidates = [path] if path.is_file() else sorted(p for p in path.rglob("*") if p.is_file())
        for p in candidates:
            if p.suffix in SUFFIXES and "__pycache__" not in p.parts and p.stat().st_size < 2**22:
                out.append(p)
    return out


FILES = _files()


def test_the_files_are_found():
    names = {p.relative_to(ROOT).as_posix() for p in FILES}
    assert {"README.md", "docs/conventions.md", "python/divecore/cli.py", ".ci/run"} <= names


@pytest.mark.parametrize("what", sorted(FORBIDDEN))
def test_no_reference_outside_the_repository(what):
    found = []
    for p in FILES:
        text = p.read_text(encoding="utf-8", errors="replace")
        for number, line in enumerate(text.splitlines(), 1):
            if FORBIDDEN[what].search(line):
                found.append(f"{p.relative_to(ROOT)}:{number}: {line.strip()[:100]}")
    assert not found, f"{what}:\n" + "\n".join(found)


def test_the_documents_named_are_in_the_repository():
    named = set()
    for p in FILES:
        named |= set(re.findall(r"\bdocs/[\w./-]+\.(?:md|py|png)", p.read_text(encoding="utf-8", errors="replace")))
    assert "docs/conventions.md" in named
    missing = sorted(n for n in named if not (ROOT / n).exists())
    assert not missing, missing


def test_the_files_the_conventions_name_exist():
    """docs/conventions.md's map of the code names files that are there (C++ headers and Python
    modules by their bare names, sub-packages with a slash)."""
    text = (ROOT / "docs" / "conventions.md").read_text(encoding="utf-8")
    table = text[text.index("## Where the code states it"):]
    headers = set(re.findall(r"`([\w]+\.hpp)`", table))
    modules = {m for m in re.findall(r"`([\w/]+\.py)`", table) if not m.startswith("tests/")}
    folders = set(re.findall(r"`(\w+)/`", table))
    include = ROOT / "cpp" / "include" / "divecore"
    package = ROOT / "python" / "divecore"
    assert headers and modules and folders
    assert sorted(h for h in headers if not (include / h).is_file()) == []
    sources = list(package.rglob("*.py"))
    python_files = {p.name for p in sources} | {p.relative_to(package).as_posix() for p in sources}
    assert sorted(m for m in modules if m not in python_files) == []
    assert sorted(f for f in folders if not (package / f).is_dir()) == []
    # and every header of the library is on the map
    assert sorted(h.name for h in include.glob("*.hpp") if h.name not in headers and h.name != "divecore.hpp") == []
