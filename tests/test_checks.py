import numpy as np
import pytest

from anim_course import _checks as C


def test_as_array_names_argument_and_shape():
    with pytest.raises(ValueError, match=r"`P` must have shape \(n, 2\)"):
        C.as_array(np.zeros((3, 3)), "P", shape=(None, 2))


def test_as_array_rejects_nan_and_strings():
    with pytest.raises(ValueError, match="`x` must contain only finite values, got 1 NaN"):
        C.as_array([0.0, np.nan], "x")
    with pytest.raises(TypeError, match="`x` must be numeric"):
        C.as_array("abc", "x")
    with pytest.raises(TypeError, match="`x`"):
        C.as_array([[1, 2], [3]], "x")


def test_check_scalar_bounds_and_types():
    assert C.check_scalar(np.float32(0.25), "t", low=0, high=1) == 0.25
    with pytest.raises(ValueError, match=r"`h` must be > 0"):
        C.check_positive(0.0, "h")
    with pytest.raises(ValueError, match=r"`t` must be <= 1"):
        C.check_unit_interval(1.5)
    with pytest.raises(TypeError, match="`t` must be a real number"):
        C.check_scalar(True, "t")
    with pytest.raises(ValueError, match="finite"):
        C.check_scalar(float("inf"), "k")


def test_check_int_choice_callable():
    assert C.check_int(3.0, "n") == 3
    with pytest.raises(TypeError):
        C.check_int(2.5, "n")
    with pytest.raises(ValueError, match="`n` must be >= 3"):
        C.check_int(2, "n", low=3)
    with pytest.raises(ValueError, match="`method` must be one of 'a', 'b'; got 'c'"):
        C.check_choice("c", "method", ["a", "b"])
    with pytest.raises(ValueError, match="`accel` must be callable"):
        C.check_callable(3, "accel")


def test_as_points_dimension():
    with pytest.raises(ValueError, match=r"shape \(n, 3\)"):
        C.as_points(np.zeros((4, 2)), "x", dim=3)
    with pytest.raises(ValueError, match="at least 3 point"):
        C.as_points(np.zeros((2, 2)), "P", dim=2, min_points=3)
