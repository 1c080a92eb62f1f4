"""Wrong types are a TypeError naming what was expected, not a NaN or numpy's parse."""

import numpy as np
import pytest

import divecore


@pytest.mark.parametrize("bad", [None, "0.5", b"0.5", "abc", {"m": 0.5}, [0.1, "x"], object()])
def test_elliptic_functions_take_numbers_only(bad):
    for call in (lambda: divecore.ellipk(bad), lambda: divecore.ellipe(bad), lambda: divecore.ellippi(bad, 0.5),
                 lambda: divecore.ellipj(bad, 0.5), lambda: divecore.ellipf(0.3, bad)):
        with pytest.raises(TypeError, match="must be a real number or an array of real numbers"):
            call()


def test_shape_arguments_take_numbers_only():
    body = divecore.Body.frohlich()
    with pytest.raises(TypeError, match="got NoneType"):
        body.inertia(None, 0.0)
    with pytest.raises(TypeError, match="got str"):
        body.momentum_shift(0.0, 0.0, "1", 0.0)
    assert body.inertia(np.float32(0.5), 1).shape == (3, 3)  # any real number type is fine
