"""The kick model against the reference it printed before it moved into the C++ core, and without scipy.

tests/data/kick_model_reference.json holds the outputs of the former Python engine (commit 62c87c2):
the tables of five_stage, nine_stage and som2twi (every row value, meta, totals and notes), the stage
sequences, max_twists, kick_timing_maximum, kick_timing_curve on a grid, wobbling_threshold and the
refusals' wording, for Body.frohlich() and frohlich_from_parts(). tests/data/make_kick_model_reference.py
wrote it (`python tests/data/make_kick_model_reference.py > tests/data/kick_model_reference.json`) and
computes the same record from the code as it is now.

Tolerances. 1e-12 relative for every number: the core evaluates the same formulas, only the order of
some operations and the areas (run_stage's quadrature to 1e-13 instead of the closed form S) differ.
Vectors L_i(0) and L_R to 1e-12 |L| (components that are zero up to rounding have no relative
accuracy). The argmax of kick_timing_maximum to 1e-7 relative, the accuracy an argmax has (about
2 sqrt(eps / kappa) T_3 with kappa = |E''| T^2 / E ~ 50), its maximum value to 1e-12. Strings exactly,
except the one deliberate change: the note on E_t names the README's Conventions and errata.
"""

import json
import math
import pathlib
import subprocess
import sys

import numpy as np
import pytest

import divecore
from divecore import kick_model

DATA = pathlib.Path(__file__).resolve().parent / "data"
sys.path.insert(0, str(DATA))
import make_kick_model_reference as reference  # noqa: E402 (found on the sys.path entry inserted above)

RELATIVE = 1e-12
ARGMAX = 1e-7
BODIES = {"frohlich": divecore.Body.frohlich, "frohlich_from_parts": divecore.frohlich_from_parts}


@pytest.fixture(scope="module")
def recorded():
    return json.loads((DATA / "kick_model_reference.json").read_text())


def compare(new, old, path, worst):
    """Assert new == old within the tolerances above; worst[quantity] collects the largest relative difference."""
    parts = path.split("/")
    key = parts[-1].split("[")[0]
    quantity = f"{parts[3].split('[')[0]}:{key}" if len(parts) > 4 else key
    if "/kick_timing_maximum[" in path and path.endswith("/value[0]"):
        quantity = "kick_timing_maximum:argmax"
    if isinstance(old, dict):
        assert set(new) == set(old), f"{path}: keys {sorted(set(new) ^ set(old))}"
        for k in old:
            compare(new[k], old[k], f"{path}/{k}", worst)
    elif isinstance(old, list) and key in ("initial", "L_R"):
        difference = max(abs(a - b) for a, b in zip(new, old)) / math.hypot(*old)
        worst[quantity] = max(worst.get(quantity, 0.0), difference)
        assert difference <= RELATIVE, f"{path}: {new} vs {old}"
    elif isinstance(old, list):
        assert len(new) == len(old), path
        for k, (a, b) in enumerate(zip(new, old)):
            compare(a, b, f"{path}[{k}]", worst)
    elif isinstance(old, float):
        difference = abs(new - old) / abs(old) if old else abs(new)
        worst[quantity] = max(worst.get(quantity, 0.0), difference)
        assert difference <= (ARGMAX if quantity.endswith("argmax") else RELATIVE), f"{path}: {new!r} vs {old!r}"
    elif isinstance(old, str):
        assert new == old, f"{path}: {new!r} vs {old!r}"
    else:
        assert new == old, f"{path}: {new!r} vs {old!r}"


def fresh(name):
    return json.loads(json.dumps(reference.record(name, BODIES[name]())))


@pytest.mark.parametrize("name", sorted(BODIES))
def test_kick_model_reproduces_its_reference(recorded, name):
    old = recorded["bodies"][name]
    assert recorded["grid"] == reference.GRID
    new = fresh(name)
    worst = {}
    for section in old:
        compare(new[section], old[section], f"/bodies/{name}/{section}", worst)
    assert worst  # the comparison did compare numbers
    print(name, {k: f"{v:.2g}" for k, v in sorted(worst.items()) if v})  # the agreement, with pytest -s


HIDE_SCIPY = """
import importlib.abc, json, sys
class NoScipy(importlib.abc.MetaPathFinder):
    def find_spec(self, name, path=None, target=None):
        if name == "scipy" or name.startswith("scipy."):
            raise ImportError("scipy is hidden by the test")
        return None
sys.meta_path.insert(0, NoScipy())
sys.path.insert(0, {data!r})
import make_kick_model_reference as reference, divecore
try:
    import scipy  # noqa: F401 (only whether it imports matters)
except ImportError:
    pass
else:
    raise SystemExit("scipy was importable")
print(json.dumps(reference.record("frohlich", divecore.Body.frohlich())))
assert not any(m == "scipy" or m.startswith("scipy.") for m in sys.modules)
"""


def test_kick_model_does_not_depend_on_scipy():
    # The tables computed in a process where scipy cannot be imported equal, bit for bit, those
    # computed here, where it can (and is imported): the kick model's roots and maxima are the core's.
    pytest.importorskip("scipy.optimize")
    out = subprocess.run([sys.executable, "-c", HIDE_SCIPY.format(data=str(DATA))], capture_output=True, text=True,
                         check=True, timeout=300)
    without = out.stdout
    assert without.strip() == json.dumps(reference.record("frohlich", divecore.Body.frohlich()))


def test_curve_is_the_scan():
    # fig:E5tk's curve and scan_e5(realistic=False) are one computation: the same bits.
    taus = np.linspace(0.0, 0.75, 301)
    for kick in ("HU", "HL"):
        curve = kick_model.kick_timing_curve(taus, kick)
        assert np.array_equal(curve, divecore.scan_e5(taus, realistic=False, kick=kick).energy)
