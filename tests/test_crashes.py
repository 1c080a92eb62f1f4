"""The crashes and hangs an independent fuzzer found, each as its reproducer. Every case runs in a
fresh interpreter (a crash or a hang fails that case, not the suite) with a timeout, and must end
in the error it names: a stack overflow of a fixed-capacity shape, a broadcast result too large to
allocate, a body with no shape coordinates, a scan whose threads cannot all start, objects that
were never initialised, loops that overflowing inputs kept from ending, and non-finite outputs."""

from __future__ import annotations

import subprocess
import sys
import textwrap

import pytest

TIMEOUT = 60

PRELUDE = "import math, resource, numpy as np, divecore\n"


def run(code, timeout=TIMEOUT):
    """(returncode, stdout, the last line of stderr) of `code` in a fresh interpreter."""
    try:
        done = subprocess.run([sys.executable, "-c", PRELUDE + textwrap.dedent(code)], capture_output=True, text=True,
                              timeout=timeout)
    except subprocess.TimeoutExpired:
        pytest.fail(f"did not return within {timeout} s (a hang): {code}")
    lines = done.stderr.strip().splitlines()
    return done.returncode, done.stdout, lines[-1] if lines else ""


def raises(code, error, *parts):
    status, _, last = run(code)
    assert status == 1, f"exit status {status} (a crash is negative or 139), stderr: {last}"
    assert last.startswith(error + ":"), last
    for part in parts:
        assert part in last, (part, last)


# 1. Fixed capacities: at most 8 shape coordinates (kMaxShape), checked before anything is written.
@pytest.mark.parametrize("code, parts", [
    ("divecore.Stage.rest_at([0.1] * 9, 1.0)", ["Stage.rest_at", "shape has 9 coordinates", "[0, 8]"]),
    ("divecore.Body.frohlich().tilt_between([0.0, 3.0], [0.1] * 9)", ["Body.tilt_between", "end has 9", "[0, 8]"]),
    ("divecore.Body.frohlich().tilt_between([0.1] * 20, [0.0, 3.0])", ["start has 20", "[0, 8]"]),
    ("divecore.Stage.move_between([0.1] * 12, [0.2] * 12, 1.0)", ["Stage.move_between", "has 12 coordinates"]),
    ("divecore.Stage.kick_between([0.1, 0.2], [0.1] * 9)", ["Stage.kick_between", "end has 9"]),
])
def test_shape_longer_than_its_capacity(code, parts):
    raises(code, "ValueError", *parts)


def test_shapes_up_to_the_capacity_still_work():
    status, out, last = run("print(divecore.Stage.rest_at([0.1] * 8, 1.0).start_shape)")
    assert status == 0, last
    assert out.count("0.1") == 8


# 2. Broadcast results too large to hold: a ValueError naming the shape and the limit, and below
# the limit an allocation that fails is a MemoryError (memory capped in the child).
@pytest.mark.parametrize("code", [
    "divecore.ellippi(np.zeros((10**5, 1)), np.zeros((1, 10**5)))",
    "divecore.ellipk(np.broadcast_to(0.5, (10**10,)))",
    "divecore.Body.frohlich().inertia(np.zeros((10**5, 1)), np.zeros((1, 10**5)))",
    "divecore.ellipj(np.zeros((1, 10**6)), np.zeros((10**6, 1)))",
    "divecore.ORBIT = divecore.RigidOrbit(np.diag([3.0, 2.0, 1.0]), [1, 2, 3]); divecore.ORBIT(np.broadcast_to(0.0, (10**9,)))",
])
def test_broadcast_beyond_the_size_limit(code):
    raises(code, "ValueError", "would have shape", "more than the limit of 2^31")


@pytest.mark.parametrize("code", [
    "divecore.ellipk(np.broadcast_to(0.5, (10**9,)))",
    "divecore.Body.frohlich().inertia(np.zeros((10**4, 1)), np.zeros((1, 2 * 10**4)))",
])
def test_broadcast_that_cannot_be_allocated(code):
    status, out, last = run(f"""
        resource.setrlimit(resource.RLIMIT_AS, (3 * 2**30, resource.getrlimit(resource.RLIMIT_AS)[1]))
        try:
            {code}
        except MemoryError:
            print("MemoryError")
    """)
    assert status == 0 and out.strip() == "MemoryError", (status, last)


# 3. A body with no shape coordinates is a rigid body.
def test_body_without_shape_coordinates():
    status, out, last = run("""
        trunk = divecore.Body.frohlich().segments[0]
        body = divecore.Body([trunk], [])
        I = body.inertia()
        assert I.shape == (3, 3) and np.allclose(I, trunk.inertia), I
        assert body.momentum_shift().shape == (3,) and not body.momentum_shift().any()
        assert body.centres().shape == (1, 3) and body.pose()[0].shape == (1, 3, 3)
        summary = divecore.run([divecore.Stage.rest_at([], 0.5)], [0.0, 100.0, 1.0], body=body)
        assert summary.duration == 0.5
        print("ok")
    """)
    assert status == 0 and out.strip() == "ok", last
