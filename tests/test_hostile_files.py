"""Hostile input that the first fuzz job could not reach: body files that are pipes, devices, huge,
nested, repeated or undecodable; integers beyond the largest float; a dive the construction cannot
verify. Each is a ValueError naming the file or argument, never a hang, a traceback or a quiet
wrong answer."""

from __future__ import annotations

import json
import os
import subprocess
import sys

import pytest

import divecore
from divecore.body.files import MAX_FILE_SIZE


def _body_dict():
    return divecore.body_to_dict(divecore.Body.frohlich())


def test_a_fifo_is_refused_not_read(tmp_path):
    fifo = tmp_path / "x.json"
    os.mkfifo(fifo)
    code = f"import divecore\ntry:\n    divecore.load_body({str(fifo)!r})\nexcept ValueError as e:\n    print(e)\n"
    run = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=60)
    assert "not a regular file" in run.stdout, run.stderr


def test_a_device_behind_a_link_is_refused(tmp_path):
    link = tmp_path / "zero.json"
    link.symlink_to("/dev/zero")
    with pytest.raises(ValueError, match="not a regular file"):
        divecore.load_body(link)


def test_a_huge_file_is_refused_before_it_is_read(tmp_path):
    path = tmp_path / "huge.json"
    with open(path, "wb") as f:
        f.truncate(MAX_FILE_SIZE + 1)
    with pytest.raises(ValueError, match="more than a body file may have"):
        divecore.load_body(path)


def test_a_key_given_twice_is_refused(tmp_path):
    text = json.dumps(_body_dict())
    path = tmp_path / "twice.json"
    path.write_text(text.replace('"mass": 66.319', '"mass": 66.319, "mass": 1.0', 1))
    with pytest.raises(ValueError, match=r"twice\.json: the key 'mass' appears twice"):
        divecore.load_body(path)


def test_deep_nesting_is_refused(tmp_path):
    path = tmp_path / "deep.json"
    path.write_text("[" * 100_000 + "]" * 100_000)
    with pytest.raises(ValueError, match="nested too deeply"):
        divecore.load_body(path)


def test_undecodable_bytes_name_the_file(tmp_path):
    path = tmp_path / "latin.json"
    path.write_bytes(b'{"name": "\xe9"}')
    with pytest.raises(ValueError, match=r"latin\.json: not UTF-8"):
        divecore.load_body(path)


def test_an_integer_beyond_the_largest_float(tmp_path):
    d = _body_dict()
    d["segments"][0]["mass"] = 10**400
    with pytest.raises(ValueError, match=r"mass = <an integer of 401 digits> is too large to be a float"):
        divecore.body_from_dict(d)
    path = tmp_path / "big.json"
    path.write_text(json.dumps(d))
    run = subprocess.run([sys.executable, "-m", "divecore", "model", "--body", str(path)], capture_output=True,
                         text=True, timeout=120)
    assert run.returncode == 1 and run.stderr.count("\n") == 1 and "Traceback" not in run.stderr
    for call, message in [(lambda: divecore.build_dive(1.5, 10**400), "twists = <an integer of 401 digits>"),
                          (lambda: divecore.build_dive(10**400, 5), "somersaults = <an integer of 401 digits>"),
                          (lambda: divecore.build_dive(1.5, 5).to_json(indent=10**400), "indent = <an integer")]:
        with pytest.raises(ValueError, match=message):
            call()


def test_a_dive_that_cannot_be_verified_is_refused_with_the_reason():
    # At l * tau_shape = 150 the moves amplify the integration error past the construction's checks.
    with pytest.raises(divecore.DiveImpossible, match=r"cannot be verified: .*return to pure somersault within"):
        divecore.build_dive(6, 12, 600)


@pytest.mark.parametrize("call, error, message", [
    (lambda: divecore.run([], orientation=[2.0, 0.0, 0.0, 0.0]), ValueError, "must be a unit quaternion"),
    (lambda: divecore.plots.animation.frames([[]]), TypeError, r"stages\[0\] must be a divecore.Stage"),
])
def test_small_holes(call, error, message):
    with pytest.raises(error, match=message):
        call()


def test_figure_arguments_are_checked(tmp_path):
    pytest.importorskip("matplotlib")
    with pytest.raises(ValueError, match=r"samples = 3 is outside \[16"):
        divecore.plots.rigid.rigidorbit(samples=3)
    for dpi in (float("nan"), 1e5, 0):
        with pytest.raises(ValueError, match="dpi = "):
            divecore.plots.render("E5tk", tmp_path / "x.png", dpi=dpi)
