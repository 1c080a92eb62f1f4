"""The body model from Python: I, A, C_i, p and J, vectorised; the closed forms of app:components."""

import math

import numpy as np
import pytest

import divecore

PI = math.pi


@pytest.fixture(scope="module")
def body():
    return divecore.Body.frohlich()


def test_layout_and_twist_inertia(body):
    # app:modelparameters: I_s = diag(21.3188, 20.6091, 0.9956), J_t = diag(18.3745, 17.6925, 0.9679).
    # The segment data give I_s,z = 0.9948 and J_t,z = 0.9671 (docs/conventions.md erratum: the paper used
    # unrounded segment data), so z is compared with those; x, y agree to the printed digits.
    np.testing.assert_allclose(np.diag(body.inertia(PI, PI)), [21.3188, 20.6091, 0.9948], rtol=1e-5, atol=5e-5)
    for shape in [(0.0, PI), (PI, 0.0)]:
        _p, J = body.principal(*shape)
        np.testing.assert_allclose(J, [18.3745, 17.6925, 0.9671], rtol=1e-5, atol=5e-5)
    p_du, _ = body.principal(0.0, PI)
    p_ud, _ = body.principal(PI, 0.0)
    assert p_du == pytest.approx(-p_ud, abs=1e-15)


def test_principal_angle_is_eq_p(body):
    I = body.inertia(0.0, PI)
    p, J = body.principal(0.0, PI)
    assert p == pytest.approx(0.5 * math.atan(2 * I[1, 2] / (I[1, 1] - I[2, 2])), rel=1e-14)  # eq:p
    R = divecore.rotation_x(p)
    np.testing.assert_allclose(R.T @ I @ R, np.diag(J), atol=1e-13)  # eq:J


def test_constants_are_derived(body):
    # app:components prints a_0..a_7 to 3 decimals; a_6 (1.74744 against 1.748) carries the same
    # unrounded-data difference as I_s,z = a_6 - 2 a_4 (docs/conventions.md).
    a = np.array(body.abduction_constants())
    printed = np.array([18.298, 0.774, 0.340, 0.038, 0.376, 16.836, 1.748, 0.758])
    tolerance = np.full(8, 5e-4 + 1e-12)
    tolerance[6] = 1e-3
    assert np.all(np.abs(a - printed) <= tolerance)


def test_closed_forms_match_general_sums(body):
    rng = np.random.default_rng(1)
    al, ar = rng.uniform(0, PI, (2, 500))
    dal, dar = rng.uniform(-4, 4, (2, 500))
    np.testing.assert_allclose(divecore.abduction_inertia(body, al, ar), body.inertia(al, ar), atol=1e-13)
    coefficients = divecore.abduction_momentum_coefficients(body, al, ar)
    A = body.momentum_shift(al, ar, dal, dar)
    np.testing.assert_allclose(A[:, 0], coefficients[:, 0] * dal + coefficients[:, 1] * dar, atol=1e-13)
    np.testing.assert_allclose(A[:, 1:], 0, atol=1e-14)  # eq:A3


def test_broadcasting(body):
    al = np.linspace(0, PI, 5)[:, None]
    ar = np.linspace(0, PI, 3)[None, :]
    I = body.inertia(al, ar)
    assert I.shape == (5, 3, 3, 3)
    np.testing.assert_allclose(I[2, 1], body.inertia(al[2, 0], ar[0, 1]), atol=0)
    assert body.inertia(0.1, 0.2).shape == (3, 3)
    assert body.momentum_shift(al, ar, 1.0, 0.0).shape == (5, 3, 3)
    p, J = body.principal(al, ar)
    assert p.shape == (5, 3) and J.shape == (5, 3, 3)
    C = body.centres(al, ar)
    assert C.shape == (5, 3, 3, 3)
    masses = np.array([s.mass for s in body.segments])
    np.testing.assert_allclose(np.einsum("k,...kj->...j", masses, C), 0, atol=1e-13)  # sum m_i C_i = 0


def test_kick_tilts(body):
    # eq:tilt, fig:fastkicks: X ~ 0.147 and Y ~ 0.330 (3 printed decimals), signs as docs/conventions.md lists.
    X = -body.tilt("LU")
    Y = body.tilt("HL")
    assert X == pytest.approx(0.147, abs=5e-4)
    assert Y == pytest.approx(0.330, abs=5e-4)
    expected = {"LU": -X, "UL": X, "HU": X, "UH": -X, "HL": Y, "LH": -Y}
    for code, value in expected.items():
        assert body.tilt(code) == pytest.approx(value, abs=1e-14), code
    assert body.tilt_between([0.0, PI], [PI, 0.0]) == pytest.approx(Y, abs=1e-15)


def test_bad_input(body):
    with pytest.raises(ValueError, match="shape"):
        body.inertia(float("nan"), 0.0)
    with pytest.raises(TypeError, match="2 array arguments"):
        body.inertia(0.0)
    with pytest.raises(ValueError, match="arm code"):
        body.tilt("QU")
    with pytest.raises(ValueError):
        body.inertia(np.zeros(3), np.zeros(4))
    with pytest.raises(ValueError, match="mass"):
        divecore.Body([body.segments[0], divecore.Segment("bad", -1.0, np.eye(3), parent=0, coordinate=0)], ["a"])


def test_custom_body_from_python(body):
    segments = list(body.segments)
    heavy = divecore.Segment(
        "left_arm",
        6.0,
        np.diag([0.2, 0.2, 0.006]),
        parent=0,
        joint_on_parent=[0, 0.2, 0.5196],
        joint_on_self=[0, 0, 0.3647],
        axis=[1, 0, 0],
        direction=1,
        coordinate=0,
    )
    other = divecore.Body([segments[0], heavy, segments[2]], ["alpha_l", "alpha_r"])
    assert other.mass == pytest.approx(body.mass + 6.0 - 4.66)
    assert other.inertia(PI, PI)[0, 0] > body.inertia(PI, PI)[0, 0]
    with pytest.raises(ValueError, match="abduction"):
        divecore.Body(
            [segments[0], heavy, segments[2]], ["alpha_l", "alpha_r"]
        ).abduction_constants()
