import numpy as np
import pytest

from anim_course.exercises import Exercise, check_answer


def test_correct_within_tolerance():
    assert check_answer(3.14159, np.pi).correct
    assert not check_answer(3.2, np.pi).correct


@pytest.mark.parametrize(
    "answer, expected, kw, phrase",
    [
        (None, 1.0, {}, "not answered"),
        (-2.0, 2.0, {}, "wrong sign"),
        (90.0, np.pi / 2, {"angle": True}, "degrees"),
        (np.pi / 2 + 2 * np.pi, np.pi / 2, {"angle": True}, "multiple of 2π"),
        ([2.0, 4.0], [1.0, 2.0], {}, "factor of 2"),
        ([3.0, 1.0, 2.0], [1.0, 2.0, 3.0], {}, "shifted by"),
        ([2.0, 1.0, 3.0], [1.0, 2.0, 3.0], {}, "wrong order"),
        ([1.0, 2.0], [1.0, 2.0, 3.0], {}, "too few"),
        ([1.0, 2.5, 3.0], [1.0, 2.0, 3.0], {}, "1 of 3 entries"),
        (1.1, 1.0, {}, "too large by 10.0%"),
        ([np.nan], [1.0], {}, "NaN"),
    ],
)
def test_diagnoses(answer, expected, kw, phrase):
    fb = check_answer(answer, expected, **kw)
    assert not fb.correct
    assert phrase in fb.message, fb.message


def test_multipart_exercise_reports_each_part():
    ex = Exercise("Lagrange system", "E, F, G?", expected={"E": 2.0, "F": 0.0, "G": 1.0},
                  solution="E = 2, F = 0, G = 1")
    fb = ex.check(E=2.0, G=-1.0)
    assert not fb.correct
    assert "1 of 3 parts right" in fb.message and "still to do: F" in fb.message
    assert ex.check({"E": 2.0, "F": 0.0, "G": 1.0}).correct
    with pytest.raises(TypeError, match="unknown part"):
        ex.check(H=1.0)
    with pytest.raises(TypeError, match="keywords"):
        ex.check(1.0)
    assert "E = 2" in ex.solution()._repr_markdown_()


def test_feedback_renders():
    fb = check_answer(1.0, 1.0)
    assert "Correct" in fb._repr_html_() and bool(fb)
