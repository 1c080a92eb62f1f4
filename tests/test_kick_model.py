"""The kick model of sec:fastkick and sec:som2twi: tab:5stage, tab:9stage, fig:E5tk, tab:som2twi.

Tolerances. PAPER = 2e-3 relative for the paper's printed numbers: the paper computed from unrounded
segment data, we from the printed Appendix A values, and docs/conventions.md measures the difference at about
0.1 % (T_3 = 33.936/l against the printed 33.961/l). Internal consistency (the kick sequence run
through `divecore.run` against the timing formulas, symmetries, closed forms against the orbits,
scaling in l) is tight: 1e-9 or better, each with its reason.
"""

import math
import pathlib
import sys

import numpy as np
import pytest

import divecore

try:
    from divecore import kick_model as km
except ImportError:  # a non-editable dev install that predates this module: read it from the source tree
    divecore.__path__.append(str(pathlib.Path(__file__).resolve().parents[1] / "python" / "divecore"))
    from divecore import kick_model as km

PI = math.pi
PAPER = 2e-3  # docs/conventions.md: ~0.1 % between the printed values and the Appendix A segment data
L = 100.0


@pytest.fixture(scope="module")
def body():
    return divecore.Body.frohlich()


@pytest.fixture(scope="module")
def five():
    return km.five_stage(1.5, 5, L)


@pytest.fixture(scope="module")
def nine():
    return km.nine_stage(1.5, 5, L)


@pytest.fixture(scope="module")
def s2t():
    return km.som2twi(L)


# ---------------------------------------------------------------------------------------- tab:5stage


def test_5stage_energies_periods_rates(five):
    s1, s3, s5 = five
    assert [r["shape"] for r in five] == ["UU", "DU", "UU"]
    assert s1["energy"] / L**2 == pytest.approx(0.0243, rel=PAPER)  # tab:5stage E_1 = 0.0243 l^2
    assert s3["energy"] / L**2 == pytest.approx(0.0452, rel=PAPER)  # E_3 = 0.0452 l^2
    assert math.isinf(s1["period"]) and math.isinf(s5["period"])  # T_1 = T_5 = inf
    assert s3["period"] * L == pytest.approx(33.9610, rel=PAPER)  # T_3 = 33.9610 / l
    assert s1["somersault_rate"] / L == pytest.approx(0.04852, rel=PAPER)  # 0.04852 l
    assert s3["somersault_rate"] / L == pytest.approx(0.05548, rel=PAPER)  # 0.05548 l
    assert s3["twist_rate"] / L == pytest.approx(0.18501, rel=PAPER)  # 0.18501 l
    assert s1["twist_rate"] == 0.0 and s5 == s1 | {"stage": 5}  # stages 1 and 5 are the same rest
    assert s3["orbit"] == "R_p L(t; E_3, J_t, T_3/4)"  # eq:L3orbit
    assert s1["initial_text"] == "(0, l, 0)" and s3["initial_text"] == "R_x(-X) l"


def test_5stage_times(five, body):
    # tab:5stage: tau_1 = tau_5 = (64.7452 m - 19.4154 n)/l, tau_3 = 33.9610 n / l,
    # total (129.4905 m - 4.8699 n)/l.
    c = km.five_stage_coefficients()
    assert c["tau1_m"] == pytest.approx(64.7452, rel=PAPER)
    assert c["tau1_n"] == pytest.approx(19.4154, rel=PAPER)
    assert c["total_m"] == pytest.approx(129.4905, rel=PAPER)
    assert c["total_n"] == pytest.approx(4.8699, rel=PAPER)
    # Our own formulas, exactly (1e-12: only rounding): tau_1 from the coefficients, tau_3 = 5 T_3.
    s1, s3, s5 = five.column("time")
    assert s1 == s5 == pytest.approx((c["tau1_m"] * 1.5 - c["tau1_n"] * 5) / L, rel=1e-12)
    assert s3 == pytest.approx(5 * c["T3"] / L, rel=1e-12)
    assert five.meta["total_time"] == pytest.approx((c["total_m"] * 1.5 - c["total_n"] * 5) / L, rel=1e-12)
    assert five.meta["total_time"] == pytest.approx(s1 + s3 + s5, rel=1e-14)
    assert five.totals["somersaults"] == pytest.approx(1.5, abs=1e-12)  # 2 pi m condition
    # The initial condition is eq:L30 (tight: the orbit's own L(0)).
    X = -body.tilt("LU")
    assert np.allclose(five[1]["initial"], divecore.rotation_x(-X) @ [0, L, 0], rtol=0, atol=1e-11)


def test_5stage_run_agrees(body):
    # The actual LU/HU kick sequence through divecore.run (exact rigid rests): somersaults m and
    # twists n to 1e-9 (the kicks' dynamic phase vanishes since L_x = 0 there; only rounding remains).
    # The twists are counted up to the HU kick: the final rest sits at the unstable equilibrium, where
    # the exact orbit through a point 1e-13 off it is ill-conditioned (test_final_rest_at_equilibrium).
    for m, n in [(1.5, 5), (2.5, 3), (1.0, 1)]:
        summary = divecore.run(km.five_stage_sequence(m, n, L), l=L, exact_rigid=True)
        assert summary.somersaults == pytest.approx(m, abs=1e-9)
        assert sum(s.twists for s in summary.stages[:-1]) == pytest.approx(n, abs=1e-9)
        assert np.allclose(summary.stages[3].end, [0, L, 0], atol=1e-9)  # HU kick returns to l


def test_final_rest_at_equilibrium():
    # tab:5stage with m = 3.5, n = 3: the final rest of 1.68 s starts 1.2e-13 off (0, l, 0); the true
    # motion (linear instability rate ~3.9/s) stays within 1e-10 of it, and so must the run.
    summary = divecore.run(km.five_stage_sequence(3.5, 3, L), l=L, exact_rigid=True)
    assert np.allclose(summary.end, [0, L, 0], rtol=0, atol=1e-8)
    assert summary.twists == pytest.approx(3, abs=1e-9)


# ---------------------------------------------------------------------------------------- tab:9stage


def test_9stage_entries(nine, body):
    _s1, s3, s5, s7, _s9 = nine
    assert [r["shape"] for r in nine] == ["UU", "DU", "UD", "DU", "UU"]
    assert s5["energy"] / L**2 == pytest.approx(0.1835, rel=PAPER)  # tab:9stage E_5 = 0.1835 l^2
    assert s5["period"] * L == pytest.approx(11.3854, rel=PAPER)  # T_5 = 11.3854 / l
    assert s5["somersault_rate"] / L == pytest.approx(0.05547, rel=PAPER)  # 0.05547 l
    assert s5["twist_rate"] / L == pytest.approx(0.55187, rel=PAPER)  # 0.55187 l
    assert s3["time"] == s7["time"]  # tau_3 = tau_7 = T_3 / 2
    assert s3["time"] * L == pytest.approx(16.9805, rel=PAPER)  # T_3 / 2 = 16.9805 / l
    assert s7["period"] == pytest.approx(s3["period"], rel=1e-13)  # stage 7 is stage 3's orbit
    assert s5["time"] == pytest.approx(4 * s5["period"], rel=1e-14)  # (n - 1) T_5
    for r in (s3, s7):
        assert r["energy"] / L**2 == pytest.approx(0.0452, rel=PAPER)
        assert r["somersault_rate"] / L == pytest.approx(0.05548, rel=PAPER)
    assert s5["orbit"] == "R_p^-1 L(t; E_5, J_t, 3T_5/4)"  # tab:9stage orbit of stage 5
    assert s7["orbit"] == "R_p L(t; E_7, J_t, 3T_7/4)"  # the paper's R_p L(t; E_3, J_t, 3T_3/4)
    # The closed forms of the initial conditions against the orbits (tight: half a period of the
    # exact orbit lands on the mirror point in the principal frame).
    X, Y = -body.tilt("LU"), body.tilt("HL")
    p, _ = body.principal(0, PI)
    R = divecore.rotation_x
    assert np.allclose(s5["initial"], -R(X + Y + 2 * p) @ [0, L, 0], rtol=0, atol=1e-10)
    assert np.allclose(s7["initial"], -R(X + 2 * p) @ [0, L, 0], rtol=0, atol=1e-10)


def test_9stage_coefficients():
    # tab:9stage: tau_1 = (64.7452 m - 6.5082 n - 12.9073)/l, total (129.4905 m - 1.6310 n - 3.2389)/l.
    c = km.nine_stage_coefficients()
    assert c["tau1_m"] == pytest.approx(64.7452, rel=PAPER)
    assert c["tau1_n"] == pytest.approx(6.5082, rel=PAPER)
    assert c["tau1_0"] == pytest.approx(12.9073, rel=PAPER)
    assert c["total_m"] == pytest.approx(129.4905, rel=PAPER)
    assert c["total_n"] == pytest.approx(1.6310, rel=PAPER)
    assert c["total_0"] == pytest.approx(3.2389, rel=PAPER)
    # Consistency with tab:5stage (tight): same m coefficient, and n = 1 is the 5-stage dive.
    c5 = km.five_stage_coefficients()
    assert c["tau1_m"] == c5["tau1_m"]
    assert c["tau1_n"] + c["tau1_0"] == pytest.approx(c5["tau1_n"], rel=1e-13)
    t9 = km.nine_stage(1.5, 1).meta["total_time"]
    assert t9 == pytest.approx(km.five_stage(1.5, 1).meta["total_time"], rel=1e-13)


@pytest.mark.parametrize("m, n", [(1.5, 5), (1.5, 12), (2.5, 7), (1.0, 2)])
def test_9stage_delta_phi_kick_against_run(m, n):
    # sec:fastkick's Delta phi_kick = sum 2 E_i tau_i / l - S(E_3) - (n - 1) S(E_5) = 2 pi m, checked
    # against the LU, HL, LH, HU kick sequence run through divecore.run (exact rigid rests, kicks
    # with their own dynamic phase and arc area): total somersaults m and twists n to 1e-9.
    summary = divecore.run(km.nine_stage_sequence(m, n, L), l=L, exact_rigid=True)
    assert [s.code for s in summary.stages if s.kind == "kick"] == ["LU", "HL", "LH", "HU"]
    assert summary.somersaults == pytest.approx(m, abs=1e-9)
    assert sum(s.twists for s in summary.stages[:-1]) == pytest.approx(n, abs=1e-9)  # see test_5stage_run_agrees
    assert np.allclose(summary.stages[7].end, [0, L, 0], atol=1e-8)  # back to pure somersault


def test_9stage_faster_for_more_twists():
    # sec:fastkick: "for n > 1 twists the diver completes the twists significantly faster with the
    # 9-stage dive", i.e. more time left in pure somersault and T_5 < T_9 for the total times.
    for n in range(2, 6):
        five, nine = km.five_stage(1.5, n), km.nine_stage(1.5, n)
        assert five.meta["total_time"] < nine.meta["total_time"]
        assert five[0]["time"] < nine[0]["time"]
        assert five[1]["time"] > nine[1]["time"] + nine[2]["time"] + nine[3]["time"]


# ---------------------------------------------------------------------------------------- max_twists


def test_max_twists():
    # sec:fastkick: "the maximal n for m = 1.5 is 5 (5-stage) and 12 (9-stage)".
    assert km.max_twists(1.5, "five-stage") == 5
    assert km.max_twists(1.5, "nine-stage") == 12
    # The edges, exactly: the maximum is feasible, one more is not.
    for mech, build in (("five-stage", km.five_stage), ("nine-stage", km.nine_stage)):
        for m in (1.5, 2.5, 3.5):
            n = km.max_twists(m, mech)
            assert build(m, n)[0]["time"] > 0
            with pytest.raises(ValueError, match="the most this"):
                build(m, n + 1)
    assert km.max_twists(1.5, "five-stage", l=37.0) == 5  # times x l: independent of l


def test_infeasible_dive_message():
    with pytest.raises(ValueError) as err:
        km.five_stage(1.5, 6)
    msg = str(err.value)
    assert msg.startswith("5 twists is the most this 5-stage dive allows with 1.5 somersaults: with 6")
    c = km.five_stage_coefficients()
    assert f"tau_1 = {(c['tau1_m'] * 1.5 - c['tau1_n'] * 6) / L:.2g} s" in msg
    with pytest.raises(ValueError, match=r"12 twists is the most this 9-stage dive allows with 1\.5 somersaults"):
        km.nine_stage(1.5, 13)
    with pytest.raises(ValueError, match="too few for any twist"):
        km.five_stage(0.1, 1)
    with pytest.raises(ValueError, match="too few for any twist"):
        km.max_twists(0.1, "nine-stage")


# ---------------------------------------------------------------------------------------- fig:E5tk


def test_kick_timing_maximum():
    T3 = km.five_stage_coefficients()["T3"] / L
    tau, E5 = km.kick_timing_maximum("HU", L)
    assert E5 / L**2 == pytest.approx(0.0885, rel=PAPER)  # fig:E5tk: E_5(T_3/2) = 0.0885 l^2
    assert tau == pytest.approx(T3 / 2, rel=1e-6)  # the numerical maximum is at T_3/2
    tau, E5 = km.kick_timing_maximum("HL", L)
    assert E5 / L**2 == pytest.approx(0.1835, rel=PAPER)  # tab:9stage: E_5 = 0.1835 l^2
    assert tau == pytest.approx(T3 / 2, rel=1e-6)
    assert E5 == pytest.approx(km.nine_stage(1.5, 5)[2]["energy"], rel=1e-12)  # the 9-stage's E_5


def test_kick_timing_curve(body):
    T3 = km.five_stage_coefficients()["T3"] / L
    t = np.linspace(0, 2 * T3, 401)
    for kick in ("HU", "HL"):
        E = km.kick_timing_curve(t, kick, L)
        assert E.shape == t.shape
        assert np.allclose(E[:201], E[200:], rtol=1e-10)  # periodic with T_3
        assert np.allclose(E, E[::-1], rtol=1e-10)  # symmetric about T_3 (time reversal)
        assert km.kick_timing_curve(t.reshape(1, -1, 1), kick, L).shape == (1, 401, 1)  # broadcasts
        assert E.max() <= km.kick_timing_maximum(kick, L)[1] * (1 + 1e-12)
    # fig:E5tk: at tau_3 = 0 mod T_3 the HU kick undoes the LU kick: pure somersault, E_5 = E_1, the
    # wobbling threshold l^2 / (2 I_s,y) (tight: R_x(X) R_x(-X) = 1).
    Isy = body.inertia(PI, PI)[1, 1]
    assert km.wobbling_threshold("HU", L) == pytest.approx(L**2 / (2 * Isy), rel=1e-14)
    assert km.kick_timing_curve(0.0, "HU", L) == pytest.approx(L**2 / (2 * Isy), rel=1e-12)
    E = km.kick_timing_curve(t, "HU", L)
    assert (E < km.wobbling_threshold("HU", L)).any() and (E > km.wobbling_threshold("HU", L)).any()
    # The curve is the energy of the actual kick: one point against divecore.run (tight).
    s = divecore.run([divecore.Stage.kick("LU"), divecore.Stage.rest("DU", 0.1), divecore.Stage.kick("HU")],
                     l=L, exact_rigid=True)
    assert km.kick_timing_curve(0.1, "HU", L) == pytest.approx(s.stages[2].energy, rel=1e-10)


# ---------------------------------------------------------------------------------------- tab:som2twi


def test_som2twi_entries(s2t):
    rows = {r["stage"]: r for r in s2t}
    assert list(rows) == [1, 3, 5, 7, 9, 11]
    assert [r["shape"] for r in s2t] == ["UU", "DU", "UD", "DU", "UD", "UU"]
    printed = {  # tab:som2twi: E_i / l^2, T_i l, twist rate / l
        3: (0.0452, 33.9610, 0.18501), 5: (0.1835, 11.3854, 0.55187), 7: (0.3786, 7.5855, 0.8283),
        9: (0.4996, 6.5410, 0.9606), 11: (0.5022, 6.2553, 1.0045),
    }
    for i, (E, T, w) in printed.items():
        assert rows[i]["energy"] / L**2 == pytest.approx(E, rel=PAPER), i
        assert rows[i]["period"] * L == pytest.approx(T, rel=PAPER), i
        assert rows[i]["twist_rate"] / L == pytest.approx(w, rel=PAPER), i
    assert rows[1]["energy"] / L**2 == pytest.approx(0.0243, rel=PAPER)
    assert rows[3]["time"] == pytest.approx(rows[3]["period"] / 2, rel=1e-14)  # T_3/2
    assert rows[5]["time"] == pytest.approx(rows[5]["period"] / 2, rel=1e-14)  # T_5/2
    assert rows[7]["time"] * L == pytest.approx(3.4946, rel=PAPER)  # tau_7 = 3.4946/l (the earlier)
    assert rows[9]["time"] * L == pytest.approx(4.0735, rel=PAPER)  # tau_9 = 4.0735/l
    assert np.allclose(np.array(rows[9]["initial"]) / L, [-0.130, -0.174, -0.976], atol=1e-3)  # L_9(0)
    assert rows[9]["orbit"].startswith("R_p^-1 L(t; E_9, J_t, ")
    assert rows[3]["orbit"] == "R_p L(t; E_3, J_t, T_3/4)" and rows[7]["orbit"] == "R_p L(t; E_7, J_t, T_7/4)"
    assert rows[5]["orbit"] == "R_p^-1 L(t; E_5, J_t, 3T_5/4)"


def test_som2twi_closed_forms(s2t, body):
    # Tight: the initial conditions of tab:som2twi in closed form against the orbits, and E_t, T_t
    # with I_s,z (the docs/conventions.md erratum).
    rows = {r["stage"]: r for r in s2t}
    X, Y = -body.tilt("LU"), body.tilt("HL")
    p, _ = body.principal(0, PI)
    R, ly = divecore.rotation_x, np.array([0, L, 0])
    assert np.allclose(rows[5]["initial"], -R(X + Y + 2 * p) @ ly, rtol=0, atol=1e-10)
    assert np.allclose(rows[7]["initial"], R(-X - 2 * Y - 4 * p) @ ly, rtol=0, atol=1e-10)
    Isz = body.inertia(PI, PI)[2, 2]
    assert s2t.meta["E_t"] == pytest.approx(L**2 / (2 * Isz), rel=1e-14)
    assert s2t.meta["T_t"] == pytest.approx(2 * PI * Isz / L, rel=1e-14)


def test_som2twi_roots(s2t, body):
    # fig:twistorbit: two tau_7 with R_x(Y) L_7(tau_7) on L_R. Tight: the same UD energy as L_R
    # (1e-12), symmetric about T_7/2 (the orbit's time reversal), and tau_9 equal to the phase-shift
    # difference of the two exact orbits through L_9(0) and L_R.
    rows = {r["stage"]: r for r in s2t}
    roots = s2t.meta["tau7_roots"]
    assert len(roots) == 2 and roots[0] < roots[1] and s2t.meta["tau7"] == roots[0]
    T7 = rows[7]["period"]
    assert roots[0] + roots[1] == pytest.approx(T7, rel=1e-10)
    X, Y = -body.tilt("LU"), body.tilt("HL")
    IUD = body.inertia(PI, 0)
    LR = divecore.rotation_x(X) @ [0, 0, -L]
    assert np.allclose(s2t.meta["L_R"], LR, atol=1e-12)
    o7 = divecore.RigidOrbit(body.inertia(0, PI), rows[7]["initial"])
    for tau7, tau9 in zip(roots, s2t.meta["tau9_roots"]):
        L9 = divecore.rotation_x(Y) @ o7(tau7)
        assert divecore.energy(IUD, L9) == pytest.approx(divecore.energy(IUD, LR), rel=1e-12)
        o9, oR = divecore.RigidOrbit(IUD, L9), divecore.RigidOrbit(IUD, LR)
        assert tau9 == pytest.approx((oR.phase_shift - o9.phase_shift) % o9.period, rel=1e-9)
        assert np.allclose(o9(tau9), LR, atol=1e-7)


def test_som2twi_without_scipy(s2t, monkeypatch):
    # scipy is a test extra the kick model does not use: the same roots with scipy.optimize hidden
    # (test_kick_model_reference.py runs the tables in a process where scipy cannot be imported at all).
    monkeypatch.setitem(sys.modules, "scipy.optimize", None)
    t = km.som2twi(L)
    assert np.allclose(t.meta["tau7_roots"], s2t.meta["tau7_roots"], rtol=1e-12)
    assert t.meta["tau9"] == pytest.approx(s2t.meta["tau9"], rel=1e-12)
    assert km.kick_timing_maximum("HL", L)[0] == pytest.approx(s2t[1]["period"] / 2, rel=1e-12)


def test_som2twi_run_reaches_pure_twist():
    # The whole kick sequence through divecore.run: it ends in the pure twist l_t = (0, 0, -l)
    # (tight: the roots are exact to rounding; 1e-7 absolute in L of size 100).
    for root in (0, 1):
        summary = divecore.run(km.som2twi_sequence(L, root=root, tau11=0.05), l=L, exact_rigid=True)
        assert np.allclose(summary.stages[-2].end, [0, 0, -L], atol=1e-7)
        assert np.allclose(summary.end, [0, 0, -L], atol=1e-7)


# ---------------------------------------------------------------------------------------- scaling


def test_scaling_in_l():
    # docs/conventions.md: times scale as 1/l, energies as l^2 (tight: the kick model has no other time scale).
    for build in (lambda l: km.five_stage(1.5, 4, l), lambda l: km.nine_stage(2.5, 9, l), km.som2twi):
        a, b = build(100.0), build(37.5)
        for ra, rb in zip(a, b):
            for key, power in (("energy", -2), ("period", 1), ("time", 1), ("twist_rate", -1)):
                va, vb = ra.get(key), rb.get(key)
                if va is None or math.isinf(va):
                    assert va == vb
                else:
                    assert va * 100.0**power == pytest.approx(vb * 37.5**power, rel=1e-11, abs=1e-14), key
    Ea = km.kick_timing_curve(np.linspace(0, 0.3, 7), "HL", 100.0) / 100.0**2
    Eb = km.kick_timing_curve(np.linspace(0, 0.3, 7) * 100.0 / 37.5, "HL", 37.5) / 37.5**2
    assert np.allclose(Ea, Eb, rtol=1e-11)


def test_table_exports(nine):
    d = nine.to_dict()
    assert d["rows"][0]["period"] is None and len(d["rows"]) == 5  # inf becomes JSON null
    assert "tab:9stage" in nine.to_text() and nine.to_csv().startswith("stage,shape,energy")
    assert nine.to_json() and nine.to_markdown()


# ---------------------------------------------------------------------------------------- bad input


@pytest.mark.parametrize(
    "call, match",
    [
        (lambda: km.five_stage(1.5, 2.5), "twists"),
        (lambda: km.five_stage(1.5, 0), "twists"),
        (lambda: km.nine_stage(-1.0, 5), "somersaults"),
        (lambda: km.nine_stage(float("nan"), 5), "somersaults"),
        (lambda: km.five_stage(1.5, 5, l=0.0), "l = "),
        (lambda: km.som2twi(l=float("inf")), "l = "),
        (lambda: km.five_stage(1.5, 5, body="no-such-body"), "body"),
        (lambda: km.max_twists(1.5, "seven-stage"), "mechanism"),
        (lambda: km.kick_timing_curve(0.1, "LU"), "kick"),
        (lambda: km.kick_timing_curve([0.1, -0.1]), "tau3"),
        (lambda: km.kick_timing_curve(np.nan), "tau3"),
        (lambda: km.kick_timing_maximum("HX"), "kick"),
        (lambda: km.wobbling_threshold("HU", l=-1.0), "l = "),
        (lambda: km.som2twi_sequence(root=2), "root"),
        (lambda: km.som2twi_sequence(tau1=-1.0), "tau1"),
    ],
)
def test_bad_input(call, match):
    with pytest.raises(ValueError, match=match):
        call()


@pytest.mark.parametrize(
    "call, match",
    [
        (lambda: km.five_stage("1.5"), "somersaults"),
        (lambda: km.five_stage(1.5, True), "twists"),
        (lambda: km.nine_stage(1.5, "5"), "twists"),
        (lambda: km.som2twi(l="100"), "l must be"),
        (lambda: km.max_twists(1.5, None), "mechanism"),
        (lambda: km.kick_timing_curve(None), "tau3"),
        (lambda: km.kick_timing_maximum(3), "kick"),
        (lambda: km.som2twi_sequence(tau11="0"), "tau11"),
    ],
)
def test_wrong_types(call, match):
    # The README's Errors: a wrong type is a TypeError naming the argument (divecore._checks).
    with pytest.raises(TypeError, match=match):
        call()


def test_impossible_dives_are_dive_impossible():
    # Like a realistic dive the mechanism cannot give: divecore.DiveImpossible, a ValueError.
    with pytest.raises(divecore.DiveImpossible, match="too few for any twist in the 5-stage dive"):
        km.five_stage(0.1, 5)
    with pytest.raises(divecore.DiveImpossible, match="12 twists is the most this 9-stage dive"):
        km.nine_stage(1.5, 13)
    with pytest.raises(divecore.DiveImpossible, match="too few for any twist"):
        km.max_twists(0.1, "five-stage")
    assert issubclass(divecore.DiveImpossible, ValueError)
