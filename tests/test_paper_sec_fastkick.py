"""Numbers of tab:5stage that follow from the body model and the rigid solution alone.

Tolerances: the paper computed from unrounded segment data, ours are the printed Appendix A values;
docs/conventions.md measures the difference at about 0.1 % (T3 = 33.936/l against 33.961/l). Printed values
are therefore compared to 2e-3 relative, and each test names the table entry it reproduces.
"""

import math

import pytest

import divecore

PI = math.pi
PAPER = 2e-3  # docs/conventions.md: ~0.1 % between the printed values and the Appendix A segment data


@pytest.fixture(scope="module")
def stage():
    body = divecore.Body.frohlich()
    l = 100.0
    X = -body.tilt("LU")
    Isy = body.inertia(PI, PI)[1, 1]
    orbit = divecore.RigidOrbit(body.inertia(0, PI), divecore.rotation_x(-X) @ [0, l, 0])  # eq:L30
    return dict(l=l, Isy=Isy, orbit=orbit, E1=l * l / (2 * Isy))


def test_energies(stage):
    l = stage["l"]
    assert stage["E1"] / l**2 == pytest.approx(0.0243, rel=PAPER)  # tab:5stage E_1 = 0.0243 l^2
    assert stage["orbit"].energy / l**2 == pytest.approx(0.0452, rel=PAPER)  # tab:5stage E_3 = 0.0452 l^2


def test_period_and_phase_shift(stage):
    orbit, l = stage["orbit"], stage["l"]
    assert orbit.period * l == pytest.approx(33.9610, rel=PAPER)  # tab:5stage T_3 = 33.9610 / l
    assert orbit.phase_shift == pytest.approx(orbit.period / 4, rel=1e-12)  # eq:L3orbit: c = T_3 / 4
    assert orbit.sign == 1  # counterclockwise twist


def test_rates(stage):
    orbit, l = stage["orbit"], stage["l"]
    assert l / stage["Isy"] / l == pytest.approx(0.04852, rel=PAPER)  # stage 1 somersault rate 0.04852 l
    # Stage 3: somersault per twist period from eq:mont, divided by T_3; twist rate 2 pi / T_3.
    somersault = (2 * orbit.energy * orbit.period / l - orbit.solid_angle) / orbit.period
    assert somersault / l == pytest.approx(0.05548, rel=PAPER)  # tab:5stage 0.05548 l
    assert 2 * PI / orbit.period / l == pytest.approx(0.18501, rel=PAPER)  # tab:5stage 0.18501 l


def test_time_coefficients(stage):
    # tab:5stage: with tau_1 = tau_5 and eq:mont summed over the stages, 2 pi m =
    # 2 (2 E_1 tau_1 / l) + n (2 E_3 T_3 / l - S_3), so tau_1 = (pi I_s,y m - n I_s,y phi_3 / 2) / l.
    orbit, l, Isy = stage["orbit"], stage["l"], stage["Isy"]
    phase_per_twist = 2 * orbit.energy * orbit.period / l - orbit.solid_angle
    assert PI * Isy == pytest.approx(64.7452, rel=PAPER)  # tau_1 = (64.7452 m - ...)/l
    assert Isy * phase_per_twist / 2 == pytest.approx(19.4154, rel=PAPER)  # tau_1 = (... - 19.4154 n)/l
    total_m = 2 * PI * Isy
    total_n = -Isy * phase_per_twist + orbit.period * l
    assert total_m == pytest.approx(129.4905, rel=PAPER)  # total (129.4905 m - 4.8699 n)/l
    assert total_n == pytest.approx(-4.8699, rel=PAPER)
