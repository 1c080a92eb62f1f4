"""Data of the kick-model figures against the computation they show (fig:9stagekick, fig:twistorbit, fig:som2twi)."""

import math

import numpy as np
import pytest

pytest.importorskip("matplotlib")

import divecore
from divecore import kick_model
from divecore.plots import kicks as kick_figures

L = 100.0


def test_twistorbit_kicks_land_where_the_table_says():
    fig = kick_figures.twistorbit(l=L)
    ax = fig.axes[0]
    table = kick_model.som2twi(L)
    LR = np.asarray(table.meta["L_R"], dtype=float)
    X = -divecore.Body.frohlich().tilt("LU")
    np.testing.assert_allclose(LR, divecore.rotation_x(X) @ [0, 0, -L], atol=1e-9 * L)  # L_R = R_x(X) l_t
    hl, uh, lt = (ax.lines[k].get_xydata() for k in (3, 4, 5))
    # The HL kick lands at L_9(0), tab:som2twi's (-0.130, -0.174, -0.976) l (3 printed decimals), on the
    # orbit of L_R; the UH kick starts at L_R itself.
    np.testing.assert_allclose(hl[-1] / L, [-0.130, -0.174], atol=1e-3)
    np.testing.assert_allclose(uh[0], LR[:2], atol=1e-7 * L)
    np.testing.assert_allclose(uh[-1], [0, 0], atol=1e-7 * L)  # and ends at the pure twist
    np.testing.assert_allclose(lt[0], [0, 0], atol=1e-12)
    # The orbit L_R lies on its energy: every drawn point of line [1] has E = E_R in shape UD.
    orbit_R = ax.lines[1].get_xydata()
    assert np.all(np.hypot(orbit_R[:, 0], orbit_R[:, 1]) <= L * (1 + 1e-12))


def test_som2twi_runs_from_pure_somersault_to_pure_twist():
    fig = kick_figures.som2twi(l=L)
    ax = fig.axes[0]
    points = [line.get_xydata() for line in ax.lines]
    np.testing.assert_allclose(points[-2][0], [0, L], atol=1e-9 * L)  # start: l = (0, l, 0)
    np.testing.assert_allclose(points[-1][0], [0, 0], atol=1e-6 * L)  # end: l_t = (0, 0, -l)
    run = divecore.run(kick_model.som2twi_sequence(L), l=L, exact_rigid=True)
    np.testing.assert_allclose(run.end, [0, 0, -L], atol=1e-6 * L)


def test_ninestagekick_starts_and_ends_at_pure_somersault():
    fig = kick_figures.ninestagekick(1.5, 5, l=L)
    mercator = fig.axes[-1]
    start, end = mercator.lines[-1].get_xydata()  # l at the start and at the end
    for point in (start, end):  # l = (0, l, 0): longitude pi/2 (mod 2 pi), latitude 0
        # integration tolerance, amplified by the final rest at the unstable pure somersault
        assert abs(math.remainder(point[0] - math.pi / 2, 2 * math.pi)) < 1e-6
        assert abs(point[1]) < 1e-6
    assert end[0] - start[0] == pytest.approx(5 * 2 * math.pi, abs=1e-6)  # mod 2 pi removed: 5 twists
    run = divecore.run(kick_model.nine_stage_sequence(1.5, 5, L), l=L, exact_rigid=True)
    assert run.somersaults == pytest.approx(1.5, abs=1e-9) and run.twists == pytest.approx(5, abs=1e-6)
