"""The rigid body's exact solution (sec:eqsystem) against scipy's integration of eq:eom."""

import math

import numpy as np
import pytest
from scipy.integrate import quad, solve_ivp

import divecore

PI = math.pi
L = 100.0


@pytest.fixture(scope="module")
def body():
    return divecore.Body.frohlich()


def integrate(I, L0, times):
    Iinv = np.linalg.inv(I)
    sol = solve_ivp(
        lambda t, y: np.cross(y, Iinv @ y), (0, times[-1]), L0, method="DOP853", rtol=1e-13, atol=1e-12 * L,
        t_eval=times,
    )
    assert sol.success
    return sol.y.T


def starts(body):
    X = -body.tilt("LU")
    return {
        "stage 3 (twisting)": (body.inertia(0, PI), divecore.rotation_x(-X) @ [0, L, 0]),
        "fast twisting": (body.inertia(PI, 0), divecore.rotation_x(0.9) @ [0, 0, -L]),
        "wobbling": (body.inertia(PI, PI), np.array([95.0, 20.0, 3.0]) * L / np.linalg.norm([95, 20, 3])),
        "asymmetric shape": (body.inertia(0.4, 2.2), np.array([10.0, 80.0, -59.0]) * L / np.linalg.norm([10, 80, -59])),
    }


@pytest.mark.parametrize("case", ["stage 3 (twisting)", "fast twisting", "wobbling", "asymmetric shape"])
def test_exact_orbit_against_integration(body, case):
    I, L0 = starts(body)[case]
    orbit = divecore.RigidOrbit(I, L0)
    times = np.linspace(0, 3.5 * orbit.period, 50)
    exact = orbit(times)
    assert exact.shape == (50, 3)
    numeric = integrate(I, L0, times)
    error = np.max(np.linalg.norm(exact - numeric, axis=1)) / L
    print(f"{case}: region {orbit.region}, max |L_exact - L_numeric| / l = {error:.2e}")
    assert error < 1e-10  # the bound for the analytic against the numerical orbit
    np.testing.assert_allclose(np.linalg.norm(exact, axis=1), L, rtol=1e-14)
    energies = 0.5 * np.einsum("ti,ij,tj->t", exact, np.linalg.inv(I), exact)
    np.testing.assert_allclose(energies, orbit.energy, rtol=1e-13)


def test_period_is_return_time(body):
    I, L0 = starts(body)["stage 3 (twisting)"]
    orbit = divecore.RigidOrbit(I, L0)
    Iinv = np.linalg.inv(I)
    # Return time: L_y passes its initial value going up again (L_y starts at its maximum here, so
    # use the crossing of the initial L_x instead, in the same direction).
    x0 = L0[0]
    direction = np.sign(np.cross(L0, Iinv @ L0)[0])

    def event(t, y):
        return y[0] - x0

    event.direction = direction
    sol = solve_ivp(
        lambda t, y: np.cross(y, Iinv @ y), (0, 1.5 * orbit.period), L0, method="DOP853", rtol=1e-13,
        atol=1e-12 * L, events=event,
    )
    crossings = sol.t_events[0][sol.t_events[0] > 1e-6]
    assert crossings[0] == pytest.approx(orbit.period, rel=1e-10)  # eq:T


def test_solid_angle_against_area_integral(body):
    # eq:S: S = A / l^2 with A = -l * integral of z d(longitude) over one period, in F_P.
    for case in ["stage 3 (twisting)", "fast twisting", "wobbling"]:
        I, L0 = starts(body)[case]
        orbit = divecore.RigidOrbit(I, L0)
        R = orbit.principal_rotation
        J = orbit.principal_moments

        def integrand(t, R=R, orbit=orbit, J=J):  # this case's orbit, bound now
            Lp = R.T @ orbit(t)
            dL = np.cross(Lp, Lp / J)
            return -Lp[2] * (Lp[0] * dL[1] - Lp[1] * dL[0]) / (Lp[0] ** 2 + Lp[1] ** 2) / L

        area, _ = quad(integrand, 0, orbit.period, epsabs=1e-13, epsrel=1e-13, limit=400)
        assert orbit.solid_angle == pytest.approx(area, abs=1e-10), case


def test_region_and_limits(body):
    Is = body.inertia(PI, PI)
    assert divecore.RigidOrbit(Is, [0, L, 0]).region == "separatrix"
    assert math.isinf(divecore.RigidOrbit(Is, [0, L, 0]).period)
    assert divecore.RigidOrbit(Is, [0, 0, -L]).solid_angle == pytest.approx(2 * PI, abs=1e-12)
    twist = divecore.RigidOrbit(Is, [0, 0, -L])
    assert twist.region == "twisting" and twist.sign == 1
    # At the stable equilibrium the period is that of small oscillations: 2 pi / omega.
    Ix, Iy, Iz = np.diag(Is)
    omega = L / Iz * math.sqrt((Ix - Iz) * (Iy - Iz) / (Ix * Iy))
    assert twist.period == pytest.approx(2 * PI / omega, rel=1e-13)


def test_bad_input(body):
    Is = body.inertia(PI, PI)
    with pytest.raises(ValueError, match="non-zero"):
        divecore.RigidOrbit(Is, [0, 0, 0])
    with pytest.raises(ValueError, match="distinct"):
        divecore.RigidOrbit(np.eye(3), [0, L, 0])
    with pytest.raises(ValueError, match="finite"):
        divecore.RigidOrbit(Is, [math.nan, L, 0])
    with pytest.raises(ValueError, match="separatrix"):
        divecore.RigidOrbit(Is, [0, L, 0]).solid_angle  # noqa: B018 (reading the property is what raises)


def test_orbit_by_energy_is_eq_L3orbit(body):
    # eq:L3orbit: L3(t) = R_p L(t; E3, J_t, T3/4) starts at L3(0) = R_x(-X) (0, l, 0) (eq:L30).
    I, L0 = starts(body)["stage 3 (twisting)"]
    through = divecore.RigidOrbit(I, L0)
    by_energy = divecore.RigidOrbit.from_energy(I, through.energy, L, through.period / 4)
    np.testing.assert_allclose(by_energy(0.0), L0, atol=1e-12 * L)
    t = np.linspace(0, 1, 7)
    np.testing.assert_allclose(by_energy(t), through(t), atol=1e-11 * L)


def test_period_and_solid_angle_broadcast(body):
    J = body.inertia(0, PI)
    _, moments = body.principal(0, PI)
    l = np.array([50.0, 100.0, 200.0])[:, None]
    fraction = np.linspace(0.05, 0.95, 4)
    low, high = l**2 / (2 * moments[0]), l**2 / (2 * moments[2])
    energies = low + fraction * (high - low)
    T = divecore.period(J, energies, l)
    S = divecore.solid_angle(J, energies, l)
    assert T.shape == S.shape == (3, 4)
    # Scaling (docs/conventions.md): with E ~ l^2 the period scales as 1/l and S is unchanged.
    np.testing.assert_allclose(T[0] * 50, T[2] * 200, rtol=1e-13)
    np.testing.assert_allclose(S[0], S[2], rtol=1e-13)
    with pytest.raises(ValueError, match="energy"):
        divecore.period(J, 0.0, 100.0)
