"""Property tests: random points, bodies and stage sequences, bounded in time."""

import math

import mpmath
import numpy as np
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

import divecore
from divecore import Stage

FAST = settings(max_examples=40, deadline=None, suppress_health_check=[HealthCheck.too_slow])
SLOW = settings(max_examples=8, deadline=None, suppress_health_check=[HealthCheck.too_slow])

parameters = st.one_of(
    st.floats(0, 1, exclude_max=True),
    st.floats(1e-13, 1e-6),
    st.floats(1e-13, 1e-6).map(lambda d: 1 - d),
)


@FAST
@given(m=parameters, u=st.floats(-1e3, 1e3))
def test_jacobi_functions_against_mpmath_and_identities(m, u):
    sn, cn, dn, _ph = divecore.ellipj(u, m)
    mpmath.mp.dps = 30
    # Absolute 1e-14, scaled by the conditioning |u| eps of the argument itself.
    tolerance = 1e-14 + 4e-16 * abs(u)
    assert abs(sn - float(mpmath.ellipfun("sn", u, m=m))) < tolerance
    assert abs(cn - float(mpmath.ellipfun("cn", u, m=m))) < tolerance
    assert abs(dn - float(mpmath.ellipfun("dn", u, m=m))) < tolerance
    assert abs(sn * sn + cn * cn - 1) < 1e-14
    assert abs(dn * dn + m * sn * sn - 1) < 1e-14


@FAST
@given(m=st.floats(0, 0.999999), u=st.floats(-5, 5), v=st.floats(-5, 5))
def test_addition_theorem_and_period(m, u, v):
    su, cu, du, _ = divecore.ellipj(u, m)
    sv, cv, dv, _ = divecore.ellipj(v, m)
    s_sum = divecore.ellipj(u + v, m)[0]
    assert abs(s_sum - (su * cv * dv + sv * cu * du) / (1 - m * su * su * sv * sv)) < 1e-12
    K = divecore.ellipk(m)
    assert abs(divecore.ellipj(u + 4 * K, m)[0] - su) < 1e-12


@FAST
@given(m=st.floats(1e-6, 1 - 1e-6))
def test_legendre_relation(m):
    K, E = divecore.ellipk(m), divecore.ellipe(m)
    Kc, Ec = divecore.ellipk(1 - m), divecore.ellipe(1 - m)
    assert abs(E * Kc + Ec * K - K * Kc - math.pi / 2) < 1e-13 * (1 + K * Kc)


@FAST
@given(n=st.one_of(st.floats(-1e6, 0.999), st.floats(-1e-8, 1e-8)), m=st.floats(0, 0.999999))
def test_pi_against_mpmath(n, m):
    mpmath.mp.dps = 30
    assert abs(divecore.ellippi(n, m) / float(mpmath.ellippi(n, m)) - 1) < 1e-14


# Distinct principal moments of a rigid body: J_z < J_y < J_x < J_y + J_z (the triangle inequality).
inertias = st.tuples(st.floats(0.3, 1.5), st.floats(0.1, 1.5), st.floats(0.05, 0.95)).map(
    lambda t: (t[0] + t[1] + t[2] * t[0], t[0] + t[1], t[0]))
directions = st.tuples(st.floats(-1, 1), st.floats(-1, 1), st.floats(-1, 1)).filter(lambda v: np.linalg.norm(v) > 0.1)


def rotated(moments, frame, angle):
    """The tensor diag(moments) turned by `angle` about the direction `frame` (Rodrigues)."""
    axis = np.array(frame) / np.linalg.norm(frame)
    K = np.array([[0, -axis[2], axis[1]], [axis[2], 0, -axis[0]], [-axis[1], axis[0], 0]])
    R = np.eye(3) + math.sin(angle) * K + (1 - math.cos(angle)) * K @ K
    return R @ np.diag(moments) @ R.T


@SLOW
@given(moments=inertias, start=directions, frame=directions, angle=st.floats(0, math.pi))
def test_random_rigid_bodies(moments, start, frame, angle):
    from scipy.integrate import solve_ivp

    I = rotated(moments, frame, angle)
    L0 = 10 * np.array(start) / np.linalg.norm(start)
    orbit = divecore.RigidOrbit(I, L0)
    if orbit.region == "separatrix" or orbit.parameter > 1 - 1e-4 or orbit.parameter < 1e-6:
        return  # near the separatrix the flow is unstable, near an equilibrium the orbit is a point:
        # both are tested in test_rigid_orbit.py
    T = orbit.period
    Iinv = np.linalg.inv(I)
    times = np.linspace(0, 1.5 * T, 7)
    sol = solve_ivp(lambda t, y: np.cross(y, Iinv @ y), (0, times[-1]), L0, method="DOP853", rtol=1e-12,
                    atol=1e-12 * 10, t_eval=times)
    assert np.max(np.abs(orbit(times) - sol.y.T)) < 1e-8 * 10
    np.testing.assert_allclose(orbit(T), L0, atol=1e-10 * 10)  # the period is the time to return
    # S against the area integral (trapezoidal on the periodic integrand, in F_P), away from the poles
    # of F_P, where the integrand's 1 / (x^2 + y^2) makes the quadrature ill-conditioned.
    t = np.linspace(0, T, 2001)[:-1]
    Lp = orbit(t) @ orbit.principal_rotation
    if np.min(np.hypot(Lp[:, 0], Lp[:, 1])) < 1.0:
        return
    dL = np.cross(Lp, Lp / orbit.principal_moments)
    rate = -Lp[:, 2] * (Lp[:, 0] * dL[:, 1] - Lp[:, 1] * dL[:, 0]) / (Lp[:, 0] ** 2 + Lp[:, 1] ** 2) / 10
    assert abs(orbit.solid_angle - rate.mean() * T) < 1e-8


@SLOW
@given(moments=inertias, start=directions, frame=directions, angle=st.floats(0, math.pi),
       turns=st.floats(0.2, 2.0))
def test_random_rigid_bodies_through_our_integrator(moments, start, frame, angle, turns):
    # The same random rigid bodies as a one-coordinate divecore.Body (a trunk with the random tensor and
    # a light point-like limb at its centre), integrated by divecore's own DOPRI5 in a rest stage.
    trunk = divecore.Segment("trunk", 50.0, rotated(moments, frame, angle))
    limb = divecore.Segment("limb", 1e-3, np.diag([2e-6, 2e-6, 1e-6]), parent=0, coordinate=0)
    body = divecore.Body([trunk, limb], ["alpha"])
    L0 = 10 * np.array(start) / np.linalg.norm(start)
    orbit = divecore.RigidOrbit(body.inertia(0.0), L0)
    if orbit.region == "separatrix" or orbit.parameter > 1 - 1e-4:
        return  # the flow is unstable near the separatrix (test_rigid_orbit.py)
    T = orbit.period if math.isfinite(orbit.period) else 1.0
    numeric = divecore.run([Stage.rest_at([0.0], turns * T)], L0, body=body, rtol=1e-12, atol=1e-12)
    exact = divecore.run([Stage.rest_at([0.0], turns * T)], L0, body=body, exact_rigid=True)
    np.testing.assert_allclose(numeric.end, orbit(turns * T), atol=1e-8 * 10)
    np.testing.assert_allclose(exact.end, orbit(turns * T), atol=1e-10 * 10)
    # the orientations agree too (the same attitude, whichever way it was computed)
    np.testing.assert_allclose(divecore.rotation_of(numeric.end_orientation),
                               divecore.rotation_of(exact.end_orientation), atol=1e-7)


rests = st.sampled_from(["UU", "DU", "UD", "DD"])


def sequences(draw_rest, times):
    stages, shape = [], "UU"
    for k, (rest, tau) in enumerate(zip(draw_rest, times)):
        if rest != shape:
            code = "".join(a if a == b else ("H" if b == "U" else "L") for a, b in zip(shape, rest))
            stages.append(Stage.move(code, 0.2 + 0.1 * (k % 2)))
            shape = rest
        stages.append(Stage.rest(shape, tau))
    return stages


@SLOW
@given(shapes=st.lists(rests, min_size=2, max_size=4), times=st.lists(st.floats(0.0, 0.3), min_size=4, max_size=4),
       tilt=st.floats(-0.5, 0.5))
def test_random_sequences(shapes, times, tilt):
    stages = sequences(shapes, times)
    L0 = divecore.rotation_x(tilt) @ [0, 100.0, 0]
    run = divecore.run(stages, L0, rtol=1e-11, atol=1e-11)
    # |L| conserved.
    assert abs(np.linalg.norm(run.end) / 100 - 1) < 1e-9
    # Cabrera's somersault (phases minus areas) equals the one read off the integrated orientation.
    phi = divecore.somersault_angle(run.end_orientation, run.end)
    assert abs(math.remainder(phi - 2 * math.pi * run.somersaults, 2 * math.pi)) < 1e-7
    # The scaling law: (2 l, tau / 2) is the same dive in scaled time.
    halved = [s.with_duration(s.duration / 2) for s in stages]
    fast = divecore.run(halved, 2 * L0, rtol=1e-11, atol=1e-11)
    assert abs(fast.somersaults - run.somersaults) < 1e-7 and abs(fast.twists - run.twists) < 1e-7
    # Time reversal: the reversed sequence from -L(end) returns to -L(0).
    back = divecore.run([s.reversed() for s in reversed(stages)], -run.end, rtol=1e-11, atol=1e-11)
    np.testing.assert_allclose(back.end, -L0, atol=1e-6 * 100)
