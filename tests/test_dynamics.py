"""Stages, runs and trajectories from Python (sec:513XD, app:eoo)."""

import math

import numpy as np
import pytest

import divecore
from divecore import Stage

L = 100.0


def paper_513xd(shape_time=0.25, scale=1.0):
    # tab:513XD's stage times as printed (3 decimals): tau_1 = tau_9 = 0.220, tau_3 = tau_7 = 0.019,
    # tau_5 = 0.322, and tau_shape = 0.25 for the moves.
    return [
        Stage.rest("UU", 0.220 * scale),
        Stage.move("LU", shape_time),
        Stage.rest("DU", 0.019 * scale),
        Stage.move("HL", shape_time),
        Stage.rest("UD", 0.322 * scale),
        Stage.move("LH", shape_time),
        Stage.rest("DU", 0.019 * scale),
        Stage.move("HU", shape_time),
        Stage.rest("UU", 0.220 * scale),
    ]


def test_printed_timings_reproduce_tab_513xd():
    # With the rounded printed times the dive is not exactly closed, so the comparison is loose:
    # energies to 0.3 % (the printed tau_3 = 0.019 has 5 % rounding, and E_5 depends on it), the
    # totals to 0.01 somersault and 0.02 twist.
    run = divecore.run(paper_513xd())
    energies = [s.energy for s in run.stages]
    printed = [242.6, 314.7, 460.0, 732.5, 1801.2, 732.5, 460.0, 314.7, 242.6]
    np.testing.assert_allclose(energies, printed, rtol=3e-3)
    np.testing.assert_allclose([s.area / L**2 for s in run.stages], [0, 0.24, 0.07, 2.38, 9.76, 2.38, 0.07, 0.24, 0],
                               atol=0.02)
    assert run.duration == pytest.approx(1.8, abs=1e-12)
    assert run.somersaults == pytest.approx(1.5, abs=0.01)
    assert run.twists == pytest.approx(5.0, abs=0.02)
    assert run.area / L**2 == pytest.approx(15.14, abs=0.05)
    assert run.dynamic_phase == pytest.approx(24.56, abs=0.05)


def test_exact_rigid_path_agrees_with_integration():
    a = divecore.run(paper_513xd(), rtol=1e-12, atol=1e-12)
    b = divecore.run(paper_513xd(), rtol=1e-12, atol=1e-12, exact_rigid=True)
    for x, y in zip(a.stages, b.stages):
        assert x.energy == pytest.approx(y.energy, rel=1e-10)
        assert x.area == pytest.approx(y.area, rel=1e-9, abs=1e-10 * L**2)  # atol of the area: atol * l^2
        assert x.twists == pytest.approx(y.twists, abs=1e-9)
        assert x.somersaults == pytest.approx(y.somersaults, abs=1e-9)
        np.testing.assert_allclose(x.end, y.end, atol=1e-8 * L)
    assert b.rhs_calls < a.rhs_calls


@pytest.mark.parametrize("code", ["DU", "UD", "UU"])
def test_long_exact_rests_count_whole_periods_once(code):
    # A rest over many periods: the exact path's area and twists (whole periods from one period's
    # quadrature, then the remainder) against the integrator over 7.3 periods, and linear in the
    # number of periods far beyond what could be integrated (the work does not grow with tau).
    L0 = divecore.rotation_x(-0.3) @ [0, L, 0]
    T = divecore.RigidOrbit(divecore.Body.frohlich().inertia(*Stage.rest(code, 1).start_shape), L0).period
    numeric = divecore.run([Stage.rest(code, 7.3 * T)], L0, rtol=1e-12, atol=1e-12).stages[0]
    exact = divecore.run([Stage.rest(code, 7.3 * T)], L0, exact_rigid=True).stages[0]
    assert exact.area == pytest.approx(numeric.area, rel=1e-9, abs=1e-10 * L**2)
    assert exact.twists == pytest.approx(numeric.twists, abs=1e-9)
    assert exact.somersaults == pytest.approx(numeric.somersaults, abs=1e-9)
    one = divecore.run([Stage.rest(code, T)], L0, exact_rigid=True).stages[0]
    part = divecore.run([Stage.rest(code, 0.3 * T)], L0, exact_rigid=True).stages[0]
    many = divecore.run([Stage.rest(code, 1e6 * T + 0.3 * T)], L0, exact_rigid=True).stages[0]
    assert many.twists == pytest.approx(1e6 * one.twists + part.twists, rel=1e-9, abs=1e-6)
    assert many.area == pytest.approx(1e6 * one.area + part.area, rel=1e-9)


def test_summary_columns_are_consistent():
    run = divecore.run(paper_513xd())
    for s in run.stages:
        l = np.linalg.norm(s.start)  # |L| of the stage (it drifts with the integration error, ~1e-9)
        assert s.dynamic_phase == pytest.approx(2 * s.energy * s.duration / l, rel=1e-14)  # eq:averageE
        assert s.somersaults == pytest.approx((s.dynamic_phase - s.area / l**2) / (2 * math.pi), rel=1e-12)
        if s.kind == "move":
            assert s.period == pytest.approx(s.duration / abs(s.twists), rel=1e-12)  # tab:513XD, T_i = tau_i / n_i
        assert np.linalg.norm(s.end) == pytest.approx(L, rel=1e-8)
    d = run.to_dict()
    assert [st["code"] for st in d["stages"]] == ["UU", "LU", "DU", "HL", "UD", "LH", "DU", "HU", "UU"]
    assert math.isinf(run.stages[0].period)  # pure somersault: T = infinity (tab:513XD)


def test_scaling_law():
    # docs/conventions.md: the same l * tau_shape gives the same dive in scaled time.
    a = divecore.run(paper_513xd(0.25, 1.0), l=100.0, rtol=1e-12, atol=1e-12)
    b = divecore.run(paper_513xd(0.125, 0.5), l=200.0, rtol=1e-12, atol=1e-12)
    for x, y in zip(a.stages, b.stages):
        assert x.energy / 100**2 == pytest.approx(y.energy / 200**2, rel=1e-9)
        assert x.area / 100**2 == pytest.approx(y.area / 200**2, rel=1e-9, abs=1e-12)
        assert x.twists == pytest.approx(y.twists, abs=1e-9)


def test_kick_stage_and_profiles():
    start = divecore.RigidOrbit(divecore.Body.frohlich().inertia(0, math.pi),
                                divecore.rotation_x(-0.147) @ [0, L, 0])(0.17)
    kick = divecore.run([Stage.kick("HL")], start).stages[0]
    assert kick.kind == "kick" and kick.duration == 0
    assert kick.end_energy / L**2 == pytest.approx(0.1835, rel=3e-3)  # tab:9stage: E_5 = 0.1835 l^2 near T_3 / 2
    for profile in ["cubic", "quintic", "linear"]:
        move = divecore.run([Stage.move("HL", 1e-5, profile)], start, rtol=1e-12, atol=1e-12).stages[0]
        np.testing.assert_allclose(move.end, kick.end, atol=1e-3 * L)
    s = Stage.move("HL", 0.25, "quintic")
    angle, rate = s.shape(np.array([0.0, 0.125, 0.25]))
    np.testing.assert_allclose(angle[1], [math.pi / 2, math.pi / 2])
    np.testing.assert_allclose(rate[[0, 2]], 0, atol=1e-12)


def test_trajectory():
    stages = paper_513xd()
    traj = divecore.trajectory(stages, samples=181)
    assert traj.t.shape == (181,) and traj.L.shape == (181, 3) and traj.q.shape == (181, 4)
    assert traj.shape.shape == (181, 2) and traj.omega.shape == (181, 3)
    # |L| holds to the integration error (rtol = 1e-10 over 1.8 s of dive: ~2e-9).
    np.testing.assert_allclose(np.linalg.norm(traj.L, axis=1), L, rtol=1e-8)
    np.testing.assert_allclose(np.linalg.norm(traj.q, axis=1), 1, rtol=1e-9)
    assert traj.stage[0] == 0 and traj.stage[-1] == 8 and np.all(np.diff(traj.stage) >= 0)
    # l = R(q) L is the fixed spatial momentum (0, l, 0).
    spatial = np.array([divecore.rotation_of(q) @ x for q, x in zip(traj.q, traj.L)])
    np.testing.assert_allclose(spatial, np.tile([0, L, 0], (181, 1)), atol=1e-7 * L)
    run = divecore.run(stages)
    np.testing.assert_allclose(traj.L[-1], run.end, atol=1e-8 * L)


def kick_513xd():
    # The 513XD's shapes with kicks for the moves (fig:9stagekick), rests of round lengths.
    return [Stage.rest("UU", 0.2), Stage.kick("LU"), Stage.rest("DU", 0.05), Stage.kick("HL"), Stage.rest("UD", 0.3),
            Stage.kick("LH"), Stage.rest("DU", 0.05), Stage.kick("HU"), Stage.rest("UU", 0.2)]


@pytest.mark.parametrize("make", [paper_513xd, kick_513xd])
def test_trajectory_running_integrals_end_at_the_run_totals(make):
    stages = make()
    traj = divecore.trajectory(stages, samples=301)
    run = divecore.run(stages)
    for name in ("dynamic_phase", "area", "twists", "somersaults"):
        values = getattr(traj, name)
        assert values.shape == (301,) and values[0] == 0.0
        assert values[-1] == pytest.approx(getattr(run, name), rel=1e-10, abs=1e-12)
    # Each stage's increments are its summary's: at the first sample of each stage the running
    # totals are the sums of the stages before it (a kick's jump is at its time, like L's).
    starts = np.cumsum([0.0] + [s.duration for s in run.stages])
    done = np.cumsum([0.0] + [s.twists for s in run.stages])
    boundary = divecore.trajectory(stages, times=starts)
    for k, t in enumerate(starts):
        later = k + 1 if k + 1 < len(stages) and stages[k].kind == "kick" else k  # after the kick
        assert boundary.t[k] == t
        assert boundary.twists[k] == pytest.approx(done[min(later, len(stages))], abs=1e-12)
    assert boundary.somersaults[-1] == pytest.approx(run.somersaults, rel=1e-10)


@pytest.mark.parametrize("make", [paper_513xd, kick_513xd])
def test_trajectory_running_somersault_is_the_orientations(make):
    # Cabrera's running somersault (dynamic phase - area / l^2) / 2 pi is, at every sample, the
    # somersault read off the integrated orientation (modulo whole turns).
    traj = divecore.trajectory(make(), samples=401)
    phi = np.array([divecore.somersault_angle(q, x) for q, x in zip(traj.q, traj.L)])
    gap = np.remainder(phi - 2 * math.pi * traj.somersaults + math.pi, 2 * math.pi) - math.pi
    assert np.max(np.abs(gap)) < 1e-8
    # Cabrera's formula with one l (each stage's |L| drifts by the integration error, ~1e-10).
    l = np.linalg.norm(traj.L[0])
    np.testing.assert_allclose(2 * math.pi * traj.somersaults, traj.dynamic_phase - traj.area / l**2, rtol=1e-8,
                               atol=1e-7)


def test_trajectory_running_twists_are_monotone_in_a_twisting_rest():
    stages = divecore.build_dive(1.5, 5).stages  # the 513XD
    start = sum(s.duration for s in stages[:2])
    for k in (2, 4, 6):  # the DU, UD and DU rests
        times = start + sum(s.duration for s in stages[2:k]) + np.linspace(0, stages[k].duration, 200, endpoint=False)
        traj = divecore.trajectory(stages, times=times)
        assert np.all(traj.stage == k)
        assert np.all(np.diff(traj.twists) > 0)


def test_bad_input():
    with pytest.raises(ValueError, match="duration"):
        Stage.rest("UU", -0.1)
    with pytest.raises(ValueError, match="moves use H or L"):
        Stage.move("UU", 0.25)
    with pytest.raises(ValueError, match="profile"):
        Stage.move("HL", 0.25, "sigmoid")
    with pytest.raises(ValueError, match="arm code"):
        Stage.rest("XY", 1.0)
    with pytest.raises(ValueError, match="rtol"):
        divecore.run([Stage.rest("UU", 1.0)], rtol=-1.0)
    with pytest.raises(ValueError, match="L0"):
        divecore.run([Stage.rest("UU", 1.0)], [1.0, 2.0])
    with pytest.raises(ValueError, match="ascending"):
        divecore.trajectory([Stage.rest("UU", 1.0)], [0.5, 0.1])
    with pytest.raises(ValueError, match="past the end"):
        divecore.trajectory([Stage.rest("UU", 1.0)], [0.5, 2.0])


def test_run_from_a_pure_twist():
    # L0 on the body z axis: the default orientation is the identity there (the gauge is singular).
    run = divecore.run([Stage.rest("UU", 0.1)], [0.0, 0.0, -L])
    np.testing.assert_allclose(run.end, [0, 0, -L], atol=1e-9 * L)
    assert run.stages[0].energy == pytest.approx(L**2 / (2 * divecore.Body.frohlich().inertia(math.pi, math.pi)[2, 2]))


# Passes near the pole (the body z axis, where the longitude's gauge is singular): exact rests and
# kicks against integrated stages and a closed form, however near the path passes.

def _rigid_body(moments=(3.25, 2.5, 1.5), frame=(0.0, 1.0, 0.0), angle=1.0):
    # A rigid trunk of principal moments `moments` turned by `angle` about `frame`, and a negligible limb.
    axis = np.array(frame) / np.linalg.norm(frame)
    K = np.array([[0, -axis[2], axis[1]], [axis[2], 0, -axis[0]], [-axis[1], axis[0], 0]])
    R = np.eye(3) + math.sin(angle) * K + (1 - math.cos(angle)) * K @ K
    trunk = divecore.Segment("trunk", 50.0, R @ np.diag(moments) @ R.T)
    limb = divecore.Segment("limb", 1e-3, np.diag([2e-6, 2e-6, 1e-6]), parent=0, coordinate=0)
    return divecore.Body([trunk, limb], ["alpha"])


def _same_rest(stage, L0, body, tol=1e-9):
    numeric = divecore.run([stage], L0, body=body, rtol=1e-13, atol=1e-13)
    exact = divecore.run([stage], L0, body=body, exact_rigid=True)
    l = np.linalg.norm(L0)
    assert exact.twists == pytest.approx(numeric.twists, abs=tol)
    assert exact.area / l**2 == pytest.approx(numeric.area / l**2, abs=tol)
    assert exact.somersaults == pytest.approx(numeric.somersaults, abs=tol)
    q, p = np.array(exact.end_orientation), np.array(numeric.end_orientation)
    assert min(np.linalg.norm(q - p), np.linalg.norm(q + p)) < tol
    np.testing.assert_allclose(exact.end, numeric.end, atol=tol * l)
    return exact


def test_exact_rest_near_the_pole_hypothesis_case():
    # Found by hypothesis: the orbit passes 1.5e-4 |L| from the body z axis; the exact rest's
    # quadrature used to miss the pass (-1.0924 twists against -1.0000, and the orientation with it).
    body = _rigid_body()
    L0 = 10 * np.array([0.0, 0.0625, 1.0]) / np.linalg.norm([0.0, 0.0625, 1.0])
    T = divecore.RigidOrbit(body.inertia(0.0), L0).period
    exact = _same_rest(Stage.rest_at([0.0], T), L0, body)
    assert exact.twists == pytest.approx(-1.0, abs=1e-12)  # a twisting orbit winds once per period


def _through(inertia, d, phi, l=L):
    # A start half a period before the orbit passes l (d cos phi, d sin phi, -sqrt(1 - d^2)).
    orbit = divecore.RigidOrbit(inertia, l * np.array([d * math.cos(phi), d * math.sin(phi), -math.sqrt(1 - d * d)]))
    return orbit(-0.5 * orbit.period), orbit.period


@pytest.mark.parametrize("d", [1e-3, 1e-4, 1e-5, 3e-6, 1e-6, 1e-7, 1e-8])
@pytest.mark.parametrize("which", ["UD", "rigid"])
def test_exact_rest_passing_the_pole(which, d):
    # Exact rests over 1.3 periods through a pass at distance d |L| from the pole against the
    # integrator (before the fix an exact UD rest lost up to pi below ~3e-6 |L|).
    body = divecore.Body.frohlich() if which == "UD" else _rigid_body()
    shape = [math.pi, 0.0] if which == "UD" else [0.0]
    for phi in (0.3, 2.0):
        L0, T = _through(body.inertia(*shape), d, phi)
        passing = divecore.RigidOrbit(body.inertia(*shape), L0)(0.5 * T)
        assert math.hypot(passing[0], passing[1]) == pytest.approx(d * L, rel=1e-6, abs=1e-13 * L)
        _same_rest(Stage.rest_at(shape, 1.3 * T), L0, body)


@pytest.mark.parametrize("code", ["HL", "LU", "HU"])
@pytest.mark.parametrize("d", [1e-3, 1e-4, 4e-5, 1e-5, 1e-6, 1e-7, 1e-8, 1e-11])
def test_kick_passing_the_pole(code, d):
    # A kick whose arc L(u) = R_x(u Theta) L- passes the pole at distance d |L| (at u = 0.37): its
    # twists and area against the regularised rate integrated in 30 digits, split at the pass.
    mp = pytest.importorskip("mpmath")
    mp.mp.dps = 30
    body = divecore.Body.frohlich()
    theta = body.tilt(code)
    for side in (1.0, -1.0):
        L0 = divecore.rotation_x(-0.37 * theta) @ (L * np.array([d, 0.0, side * math.sqrt(1 - d * d)]))
        kick = divecore.run([Stage.kick(code)], L0).stages[0]
        x0, y0, z0 = (mp.mpf(float(c)) for c in L0)
        eps2 = (mp.mpf(1e-11) * L) ** 2

        def rate(t, area, x0=x0, y0=y0, z0=z0, eps2=eps2):
            y, z = y0 * mp.cos(t) - z0 * mp.sin(t), y0 * mp.sin(t) + z0 * mp.cos(t)
            winding = -x0 * z / (x0**2 + y**2 + eps2)
            return -L * z * winding if area else winding

        cuts = [0, 0.37 * theta, theta]  # mpmath integrates from 0 to theta along them, either sign
        winding = mp.quad(lambda t: rate(t, False), cuts, maxdegree=10)
        area = mp.quad(lambda t: rate(t, True), cuts, maxdegree=10)
        assert kick.twists == pytest.approx(float(winding) / (2 * math.pi), abs=1e-12)
        assert kick.area / L**2 == pytest.approx(float(area) / L**2, abs=1e-12)
