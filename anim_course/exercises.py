"""The answer checker used by every notebook's Exercises (练习) section.

A student computes a number, a vector or several named quantities by hand (or with a few
lines of numpy) and hands them to :meth:`Exercise.check`. The checker answers right or
wrong and, when wrong, *why*: a wrong shape, a sign error, degrees instead of radians, a
factor of two, the right values in the wrong order, which entries are off and by how
much. :meth:`Exercise.solution` reveals the worked solution.

Nothing here imports a display library: the feedback objects render themselves in
Jupyter through ``_repr_html_`` and print as plain text elsewhere.

Examples
--------
>>> ex = Exercise("Edge length", "Length of the edge from (0, 0) to (3, 4)?", expected=5.0)
>>> bool(ex.check(5.0))
True
>>> fb = ex.check(-5.0)
>>> fb.correct, "sign" in fb.message
(False, True)
"""

from __future__ import annotations

import html
from dataclasses import dataclass, field
from typing import Any, Callable, Mapping

import numpy as np

__all__ = ["Feedback", "Solution", "Exercise", "check_answer"]


@dataclass
class Feedback:
    """The checker's verdict: ``correct`` and a message a student can act on."""

    correct: bool
    message: str
    details: list[str] = field(default_factory=list)

    def __bool__(self) -> bool:
        return self.correct

    def __str__(self) -> str:
        mark = "✔ Correct" if self.correct else "✘ Not yet"
        lines = [f"{mark}: {self.message}"] + [f"  - {d}" for d in self.details]
        return "\n".join(lines)

    __repr__ = __str__

    def _repr_html_(self) -> str:
        colour = "#1b7f3b" if self.correct else "#b3261e"
        mark = "✔ Correct" if self.correct else "✘ Not yet"
        items = "".join(f"<li>{html.escape(d)}</li>" for d in self.details)
        extra = f"<ul style='margin:0.2em 0'>{items}</ul>" if items else ""
        return (
            f"<div style='border-left:4px solid {colour};padding:0.3em 0.8em'>"
            f"<b style='color:{colour}'>{mark}</b>: {html.escape(self.message)}{extra}</div>"
        )


@dataclass
class Solution:
    """A worked solution in Markdown, folded in HTML until the student opens it."""

    title: str
    text: str

    def __str__(self) -> str:
        return f"{self.title}\n{self.text}"

    __repr__ = __str__

    def _repr_markdown_(self) -> str:
        return f"**{self.title}: worked solution**\n\n{self.text}"


def _fmt(x: Any) -> str:
    arr = np.asarray(x, dtype=float)
    if arr.ndim == 0:
        return f"{float(arr):.6g}"
    return np.array2string(arr, precision=5, suppress_small=True, separator=", ")


def _close(a: np.ndarray, b: np.ndarray, rtol: float, atol: float) -> bool:
    return a.shape == b.shape and bool(np.allclose(a, b, rtol=rtol, atol=atol))


def check_answer(
    answer: Any,
    expected: Any,
    *,
    name: str = "answer",
    rtol: float = 1e-3,
    atol: float = 1e-6,
    angle: bool = False,
) -> Feedback:
    """Compare a student's numeric ``answer`` with ``expected`` and explain the difference.

    Parameters
    ----------
    answer : scalar or array_like
        What the student computed. ``None`` or ``...`` means "not answered yet".
    expected : scalar or array_like
        The correct value.
    name : str, optional
        The quantity's name, used in the message (for instance ``"theta"``).
    rtol, atol : float, optional
        Tolerances as in :func:`numpy.allclose`; the default relative tolerance 1e-3
        accepts answers rounded to about four significant figures.
    angle : bool, optional
        The quantity is an angle in radians: also diagnose answers given in degrees
        and answers that differ by a full turn.

    Returns
    -------
    Feedback
        ``correct`` and a message with a hint.

    Examples
    --------
    >>> check_answer([1.0, 2.0], [2.0, 4.0]).message
    'answer is off by a constant factor of 0.5 (a missing factor 2?)'
    """
    if answer is None or answer is Ellipsis:
        who = "not answered yet" if name == "answer" else f"{name} is not answered yet"
        return Feedback(False, f"{who}: replace `...` with your value")
    exp = np.asarray(expected, dtype=float)
    try:
        ans = np.asarray(answer, dtype=float)
    except (TypeError, ValueError):
        return Feedback(
            False, f"{name} must be a number or an array of numbers, got {type(answer).__name__}"
        )
    if ans.shape != exp.shape:
        if ans.size == exp.size:
            ans = ans.reshape(exp.shape)
        else:
            hint = f"{name} should have shape {exp.shape}, yours has shape {ans.shape}"
            if exp.ndim == 1 and ans.ndim == 1:
                diff = ans.size - exp.size
                hint += f" ({abs(diff)} {'too many' if diff > 0 else 'too few'} entries"
                hint += "; check the index range, e.g. i = 0..m)"
            return Feedback(False, hint)
    if not np.all(np.isfinite(ans)):
        return Feedback(False, f"{name} contains NaN or infinity: check for a division by zero")
    if _close(ans, exp, rtol, atol):
        return Feedback(True, f"{name} = {_fmt(ans)}")

    # Diagnose the most common slips, from the most specific to the most general.
    if _close(-ans, exp, rtol, atol):
        return Feedback(False, f"{name} has the wrong sign: check the orientation or a minus sign")
    if angle:
        if _close(np.deg2rad(ans), exp, rtol, atol):
            return Feedback(False, f"{name} looks like degrees: the course uses radians")
        wrapped = (ans - exp + np.pi) % (2 * np.pi) - np.pi
        if np.allclose(wrapped, 0.0, atol=max(atol, 1e-6)):
            return Feedback(
                False, f"{name} differs by a multiple of 2π: bring the angle into (−π, π]"
            )
    if exp.ndim >= 1 and ans.size > 1:
        if _close(np.sort(ans.ravel()), np.sort(exp.ravel()), rtol, atol):
            if exp.ndim == 1:
                for k in range(1, exp.size):
                    if _close(np.roll(ans, k), exp, rtol, atol):
                        return Feedback(
                            False,
                            f"{name} has the right values, shifted by {k} position(s): "
                            "check which index you start from",
                        )
            return Feedback(False, f"{name} has the right values in the wrong order")
    nz = np.abs(exp) > atol
    if np.any(nz) and np.all(np.abs(ans[~nz]) <= atol if np.any(~nz) else True):
        ratio = ans[nz] / exp[nz]
        r = float(np.median(ratio))
        if np.allclose(ratio, r, rtol=rtol) and abs(r - 1) > rtol:
            for f, why in ((2.0, "an extra factor 2?"), (0.5, "a missing factor 2?"),
                           (-2.0, "a factor −2?"), (-0.5, "a factor −1/2?")):
                if abs(r - f) <= rtol * abs(f):
                    return Feedback(False, f"{name} is off by a constant factor of {f:g} ({why})")
            if int(nz.sum()) >= 2:
                return Feedback(False, f"{name} is off by a constant factor of {r:.4g}")
    if exp.ndim == 0:
        rel = (float(ans) - float(exp)) / max(abs(float(exp)), atol)
        way = "too large" if rel > 0 else "too small"
        return Feedback(False, f"{name} is {way} by {abs(rel):.1%}")
    bad = ~np.isclose(ans, exp, rtol=rtol, atol=atol)
    idx = [tuple(int(i) for i in ix) if len(ix) > 1 else int(ix[0]) for ix in np.argwhere(bad)]
    shown = ", ".join(str(i) for i in idx[:6]) + (" …" if len(idx) > 6 else "")
    return Feedback(
        False,
        f"{int(bad.sum())} of {bad.size} entries of {name} are off (at index {shown})",
    )


class Exercise:
    """One exam-style calculation with a checker and a worked solution.

    Parameters
    ----------
    title : str
        A short title, e.g. ``"Edge tweaking for a triangle"``.
    question : str
        The problem statement (Markdown), shown by ``repr``.
    expected : scalar, array_like or mapping
        The correct answer. A mapping of names to values makes a multi-part exercise:
        ``check`` then accepts the parts as keyword arguments (or one dict) and reports
        on each part it is given.
    solution : str or callable, optional
        The worked solution in Markdown, or a function returning it.
    rtol, atol : float, optional
        Tolerances for the comparison (see :func:`check_answer`).
    angles : iterable of str, optional
        Names of parts that are angles (diagnose degrees and full turns); use
        ``angles=True`` for a single-part exercise whose answer is an angle.

    Examples
    --------
    >>> ex = Exercise("Sum", "E + F?", expected={"E": 1.0, "F": 2.0})
    >>> fb = ex.check(E=1.0, F=-2.0)
    >>> fb.correct, fb.details[1]
    (False, 'F has the wrong sign: check the orientation or a minus sign')
    """

    def __init__(
        self,
        title: str,
        question: str,
        expected: Any,
        solution: str | Callable[[], str] | None = None,
        *,
        rtol: float = 1e-3,
        atol: float = 1e-6,
        angles: Any = (),
    ) -> None:
        self.title = title
        self.question = question
        self.expected = expected
        self._solution = solution
        self.rtol = rtol
        self.atol = atol
        self.angles = angles

    @property
    def parts(self) -> list[str] | None:
        """Names of the parts of a multi-part exercise, or None."""
        return list(self.expected) if isinstance(self.expected, Mapping) else None

    def check(self, answer: Any = None, /, **parts: Any) -> Feedback:
        """Check an answer (or named parts) and return a :class:`Feedback`."""
        if self.parts is None:
            if parts:
                raise TypeError(
                    f"exercise {self.title!r} has a single answer: call check(value)"
                )
            return check_answer(
                answer, self.expected, name="answer", rtol=self.rtol, atol=self.atol,
                angle=self.angles is True,
            )
        if isinstance(answer, Mapping):
            parts = {**answer, **parts}
        elif answer is not None:
            raise TypeError(
                f"exercise {self.title!r} has parts {self.parts}: "
                "pass them as keywords, e.g. check(" + f"{self.parts[0]}=...)"
            )
        unknown = sorted(set(parts) - set(self.parts))
        if unknown:
            raise TypeError(f"unknown part(s) {unknown}; this exercise has {self.parts}")
        if not parts:
            return Feedback(False, f"no parts given: this exercise asks for {self.parts}")
        angles = set(self.angles) if not isinstance(self.angles, bool) else set()
        verdicts = {
            k: check_answer(
                parts[k], self.expected[k], name=k, rtol=self.rtol, atol=self.atol,
                angle=k in angles,
            )
            for k in self.parts
            if k in parts
        }
        missing = [k for k in self.parts if k not in parts]
        right = [k for k, v in verdicts.items() if v.correct]
        details = [v.message for v in verdicts.values()]
        if len(right) == len(self.parts):
            return Feedback(True, f"all {len(self.parts)} parts are right", details)
        msg = f"{len(right)} of {len(self.parts)} parts right"
        if missing:
            msg += f"; still to do: {', '.join(missing)}"
        return Feedback(False, msg, details)

    def solution(self) -> Solution:
        """The worked solution (rendered as Markdown in Jupyter)."""
        if self._solution is None:
            text = f"Answer: {self._answer_text()}"
        elif callable(self._solution):
            text = self._solution()
        else:
            text = self._solution
        return Solution(self.title, text)

    def _answer_text(self) -> str:
        if self.parts is None:
            return _fmt(self.expected)
        return ", ".join(f"{k} = {_fmt(v)}" for k, v in self.expected.items())

    def __repr__(self) -> str:
        return f"Exercise: {self.title}\n{self.question}"

    def _repr_markdown_(self) -> str:
        how = (
            f"`check({', '.join(p + '=...' for p in self.parts)})`"
            if self.parts
            else "`check(value)`"
        )
        return f"**Exercise: {self.title}**\n\n{self.question}\n\nAnswer with {how}."
