"""With Frohlich's unrounded part data the paper's numbers come out to their printed digits.

The README's "Conventions and errata": the paper computed with unrounded segment data, which is
why Appendix A's rounded values give results ~0.1 % off. divecore.frohlich_from_parts() rebuilds the
three segments from the twelve parts of tab:dimensions (divecore/body/frohlich.py states its
placement assumptions); with it the printed values are reproduced to half a unit of their last
printed digit (a few to one unit where the paper's own rounding of an intermediate shows, said at
each).
"""

import pytest

import divecore
from divecore import kick_model


def digits(value, printed, decimals, units=0.5):
    return abs(value - printed) <= units * 10.0**-decimals


@pytest.fixture(scope="module")
def body():
    return divecore.frohlich_from_parts()


@pytest.fixture(scope="module")
def dive(body):
    return divecore.build_dive(1.5, 5, 100.0, 0.25, body=body)


def test_app_modelparameters(body):
    import math

    import numpy as np

    Is = np.diag(body.inertia(math.pi, math.pi))
    assert all(digits(x, p, 4) for x, p in zip(Is, [21.3188, 20.6091, 0.9956]))  # I_s
    _, J = body.principal(0, math.pi)
    assert all(digits(x, p, 4) for x, p in zip(J, [18.3745, 17.6925, 0.9679]))  # J_t


def test_tab_5stage_and_9stage_coefficients(body):
    c5 = kick_model.five_stage_coefficients(body)
    assert digits(c5["tau1_m"], 64.7452, 4) and digits(c5["tau1_n"], 19.4154, 4)
    assert digits(c5["total_m"], 129.4905, 4) and digits(c5["total_n"], 4.8699, 4)
    assert digits(c5["T3"], 33.9610, 4)
    c9 = kick_model.nine_stage_coefficients(body)
    assert digits(c9["tau1_n"], 6.5082, 4) and digits(c9["tau1_0"], 12.9073, 4)
    assert digits(c9["total_n"], 1.6310, 4) and digits(c9["total_0"], 3.2389, 4)
    assert digits(c9["T5"], 11.3854, 4)


def test_fig_slowenergies_captions(dive):
    assert digits(dive.energy5, 1801.23, 2)  # fig:E5slow: maximum E_5 = 1801.23
    assert digits(dive.tau3 / dive.period3, 0.0564, 4)  # at tau_3 = 0.0564 T_3
    assert digits(dive.energy3, 460.012, 3)  # fig:E7slow: minimum E_7 = 460.012 (= E_3)
    assert digits(dive.tau5 / dive.period5 - dive.whole_periods5, 0.7984, 4)  # at tau_5 = 0.7984 T_5


def test_fig_areas_captions(dive):
    a = dive.areas
    assert digits(a["A2"], 2406.62, 2)  # fig:areas
    assert digits(a["A3"], 722.037, 3, units=1.5)  # printed 722.037, ours 722.0361
    assert digits(a["A4"], 23770.8, 1)
    assert digits(a["A5"], 97593.3, 1, units=1.0)  # printed 97593.3, ours 97593.25
    assert digits(dive.total_area, 151392, 0)  # A = 151392


def test_tab_513xd_energies(dive):
    printed = [242.6, 314.7, 460.0, 732.5, 1801.2, 732.5, 460.0, 314.7, 242.6]
    assert all(digits(s.energy, p, 1) for s, p in zip(dive.summaries, printed))
