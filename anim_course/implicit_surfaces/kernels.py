"""Field kernels (势函数 / 核函数) of implicit surfaces, each with its derivative.

A metaball (元球) :math:`P_i` contributes :math:`f_i(r)` to the scalar field, where
:math:`r = \\sqrt{(x-x_i)^2 + (y-y_i)^2 + (z-z_i)^2}` is the distance from its centre and
:math:`R_i` its effective radius (有效半径). The kernels here:

* :func:`wyvill` – Wyvill's six-degree polynomial (六次多项式) of the notes,
  compact support (0 for :math:`r \\ge R`);
* :func:`nishimura` – the "metaball" piecewise quadratic of Nishimura et al.,
  compact support;
* :func:`blinn` – Blinn's exponential "blobby" density :math:`b\\,e^{-a r^2}`;
* :func:`gaussian` – the notes' convolution kernel :math:`h(r) = \\exp(-a^2 r^2)`.

Each ``*_derivative`` returns :math:`\\mathrm{d}f/\\mathrm{d}r`; the field's gradient is then
:math:`\\nabla f_i = f_i'(r)\\,(\\mathbf P - \\mathbf P_i)/r`.

:data:`KERNELS` maps a kernel name to ``(value(q), dvalue/dq(q), support)`` written in the
normalised distance :math:`q = r/R` (with :math:`f(0) = 1`), which is what
:func:`~anim_course.implicit_surfaces.fields.metaball_field` uses.

Examples
--------
>>> float(wyvill(0.5, 1.0)), float(wyvill(1.0, 1.0)), float(wyvill_derivative(1.0, 1.0))
(0.5, 0.0, 0.0)
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Callable

import numpy as np

from .._checks import as_array, check_positive, check_scalar

__all__ = [
    "WYVILL_COEFFICIENTS",
    "wyvill",
    "wyvill_derivative",
    "wyvill_radius",
    "nishimura",
    "nishimura_derivative",
    "blinn",
    "blinn_derivative",
    "gaussian",
    "gaussian_derivative",
    "Kernel",
    "KERNELS",
    "kernel_names",
]

#: Wyvill's polynomial in :math:`s = (r/R)^2`, as integers over 9 (highest power first):
#: :math:`f = (-4 s^3 + 17 s^2 - 22 s + 9) / 9`.
WYVILL_COEFFICIENTS = (-4, 17, -22, 9)


def _distances(r, name="r"):
    r = as_array(r, name, dtype=float)
    if np.any(r < 0):
        raise ValueError(f"`{name}` must be distances >= 0, got a minimum of {r.min()}")
    return r


def _radius(R, name="R"):
    return check_positive(R, name)


# --------------------------------------------------------------------------------------
# Wyvill's six-degree polynomial (notes: "Wyvill的六次多项式")
# --------------------------------------------------------------------------------------


def _wyvill_q(q):
    # f(q) = -4/9 q^6 + 17/9 q^4 - 22/9 q^2 + 1 for 0 <= q <= 1, 0 beyond (notes, Wyvill).
    # Horner in s = q^2 with integer coefficients, divided by 9 last: exact at q = 1/2.
    s = q * q
    a, b, c, d = WYVILL_COEFFICIENTS
    f = (((a * s + b) * s + c) * s + d) / 9.0
    return np.where(q < 1.0, f, 0.0)


def _wyvill_q2(s):
    # the same polynomial written in s = q^2 (valid for 0 <= s <= 1)
    a, b, c, d = WYVILL_COEFFICIENTS
    return (((a * s + b) * s + c) * s + d) / 9.0


def _wyvill_dq(q):
    # df/dq = (-24 q^5 + 68 q^3 - 44 q) / 9 = 4 q (-6 q^4 + 17 q^2 - 11) / 9
    s = q * q
    d = 4.0 * q * ((-6.0 * s + 17.0) * s - 11.0) / 9.0
    return np.where(q < 1.0, d, 0.0)


def wyvill(r, R):
    """Wyvill's six-degree polynomial field function (Wyvill 六次多项式势函数).

    .. math::

        f(r) = \\begin{cases}
          -\\frac{4}{9}\\left(\\frac{r}{R}\\right)^6 + \\frac{17}{9}\\left(\\frac{r}{R}\\right)^4
          - \\frac{22}{9}\\left(\\frac{r}{R}\\right)^2 + 1, & 0 \\le r \\le R\\\\
          0, & r \\ge R
        \\end{cases}

    Properties: :math:`f(0) = 1`, :math:`f(R) = 0`, :math:`f(R/2) = 1/2`, zero slope at
    :math:`r = 0` and :math:`r = R` (so a ball blends smoothly into its neighbours and
    its influence ends smoothly), and only even powers of :math:`r` (no square root is
    needed: :math:`r^2` is enough).

    Parameters
    ----------
    r : array_like
        Distances from the ball's centre, ``>= 0``.
    R : float
        Effective radius :math:`R_i` (> 0).

    Returns
    -------
    numpy.ndarray
        Field values, same shape as ``r`` (a 0-d array for a scalar).

    Raises
    ------
    ValueError
        If ``R <= 0`` or a distance is negative.

    References
    ----------
    G. Wyvill, C. McPheeters, B. Wyvill, "Data structure for soft objects",
    The Visual Computer 2(4), 1986, 227–234.

    Examples
    --------
    >>> wyvill([0.0, 0.5, 1.0, 2.0], 1.0)
    array([1. , 0.5, 0. , 0. ])
    """
    R = _radius(R)
    return _wyvill_q(_distances(r) / R)


def wyvill_derivative(r, R):
    """Slope :math:`\\mathrm{d}f/\\mathrm{d}r` of :func:`wyvill`.

    .. math:: f'(r) = \\frac{1}{R}\\left(-\\frac{24}{9}q^5 + \\frac{68}{9}q^3
              - \\frac{44}{9}q\\right),\\quad q = r/R \\le 1;\\qquad 0 \\text{ beyond.}

    Parameters
    ----------
    r : array_like
        Distances, ``>= 0``.
    R : float
        Effective radius (> 0).

    Returns
    -------
    numpy.ndarray

    Raises
    ------
    ValueError
        If ``R <= 0`` or a distance is negative.

    References
    ----------
    G. Wyvill, C. McPheeters, B. Wyvill, "Data structure for soft objects", 1986.

    Examples
    --------
    >>> wyvill_derivative([0.0, 2.0, 3.0], 2.0)
    array([0., 0., 0.])
    """
    R = _radius(R)
    return _wyvill_dq(_distances(r) / R) / R + 0.0  # + 0.0 turns -0.0 into 0.0


def wyvill_radius(c, R=1.0):
    """Radius at which a single Wyvill ball's field equals the threshold ``c``.

    Solves :math:`f(r) = c` for :math:`0 < c < 1`: with :math:`s = (r/R)^2` the notes'
    polynomial becomes the cubic :math:`-4s^3 + 17s^2 - 22s + 9(1 - c) = 0`, which is
    strictly decreasing on :math:`[0, 1]` (its slope :math:`-2(6s - 11)(s - 1)` has no
    root inside), so it has exactly one root there; :math:`r = R\\sqrt{s}`.

    Parameters
    ----------
    c : float
        Threshold, ``0 < c < 1``.
    R : float, optional
        Effective radius (> 0).

    Returns
    -------
    float
        The radius of the isolated ball's surface :math:`F = c`.

    Raises
    ------
    ValueError
        If ``c`` is not strictly between 0 and 1 (no surface, or just the centre) or
        ``R <= 0``.

    References
    ----------
    G. Wyvill, C. McPheeters, B. Wyvill, "Data structure for soft objects", 1986.

    Examples
    --------
    >>> wyvill_radius(0.5, 2.0)
    1.0
    """
    c = check_scalar(c, "c", low=0.0, high=1.0, low_inclusive=False, high_inclusive=False)
    R = _radius(R)
    a, b, cc, d = WYVILL_COEFFICIENTS
    roots = np.roots([a, b, cc, d - 9.0 * c])
    real = roots[np.abs(roots.imag) < 1e-9].real
    s = real[(real >= -1e-12) & (real <= 1 + 1e-12)]
    s = float(np.clip(s[0], 0.0, 1.0))
    # one Newton step on the cubic polishes the root to rounding
    p = ((a * s + b) * s + cc) * s + d - 9.0 * c
    dp = (3 * a * s + 2 * b) * s + cc
    if dp != 0:
        s = min(max(s - p / dp, 0.0), 1.0)
    return float(R * np.sqrt(s))


# --------------------------------------------------------------------------------------
# Nishimura's "metaball" piecewise quadratic
# --------------------------------------------------------------------------------------


def _wyvill_g(q):
    # (df/dq) / q, so that grad f = f'(r) (P - P_i) / r needs no division by r
    s = q * q
    return np.where(q < 1.0, 4.0 * ((-6.0 * s + 17.0) * s - 11.0) / 9.0, 0.0)


def _nishimura_q(q):
    # f = 1 - 3 q^2 (0 <= q <= 1/3);  3/2 (1 - q)^2 (1/3 <= q <= 1);  0 beyond
    inner = 1.0 - 3.0 * q * q
    outer = 1.5 * (1.0 - q) ** 2
    return np.where(q <= 1.0 / 3.0, inner, np.where(q < 1.0, outer, 0.0))


def _nishimura_dq(q):
    inner = -6.0 * q
    outer = -3.0 * (1.0 - q)
    return np.where(q <= 1.0 / 3.0, inner, np.where(q < 1.0, outer, 0.0))


def _nishimura_g(q):
    with np.errstate(divide="ignore", invalid="ignore"):
        outer = -3.0 * (1.0 - q) / q
    return np.where(q <= 1.0 / 3.0, -6.0, np.where(q < 1.0, outer, 0.0))


def nishimura(r, R):
    """The metaball (Nishimura) piecewise quadratic field function.

    .. math::

        f(r) = \\begin{cases}
          1 - 3 (r/R)^2, & 0 \\le r \\le R/3\\\\
          \\tfrac{3}{2}\\,(1 - r/R)^2, & R/3 \\le r \\le R\\\\
          0, & r \\ge R
        \\end{cases}

    Cheap (quadratics only), :math:`C^1` everywhere (both pieces meet at
    :math:`f(R/3) = 2/3` with slope :math:`-2/R`), :math:`f(0) = 1`, :math:`f(R) = 0`,
    zero slope at both ends.

    Parameters
    ----------
    r : array_like
        Distances, ``>= 0``.
    R : float
        Effective radius (> 0).

    Returns
    -------
    numpy.ndarray

    Raises
    ------
    ValueError
        If ``R <= 0`` or a distance is negative.

    References
    ----------
    H. Nishimura, M. Hirai, T. Kawai, T. Kawata, I. Shirakawa, K. Omura, "Object
    modeling by distribution function and a method of image generation", Trans. IECE
    Japan J68-D(4), 1985, 718–725.

    Examples
    --------
    >>> nishimura([0.0, 1.0], 3.0)
    array([1.        , 0.66666667])
    """
    R = _radius(R)
    return _nishimura_q(_distances(r) / R)


def nishimura_derivative(r, R):
    """Slope :math:`\\mathrm{d}f/\\mathrm{d}r` of :func:`nishimura`.

    Parameters
    ----------
    r : array_like
        Distances, ``>= 0``.
    R : float
        Effective radius (> 0).

    Returns
    -------
    numpy.ndarray

    Raises
    ------
    ValueError
        If ``R <= 0`` or a distance is negative.

    References
    ----------
    H. Nishimura et al., 1985 (see :func:`nishimura`).

    Examples
    --------
    >>> nishimura_derivative([0.0, 3.0], 3.0)
    array([0., 0.])
    """
    R = _radius(R)
    return _nishimura_dq(_distances(r) / R) / R + 0.0


# --------------------------------------------------------------------------------------
# Blinn's exponential blob and the Gaussian kernel of the notes
# --------------------------------------------------------------------------------------


def blinn(r, a=1.0, b=1.0):
    """Blinn's "blobby molecule" density :math:`D(r) = b\\,e^{-a r^2}`.

    Infinite support: every blob influences every point, so a field of many blobs
    costs (points × blobs) unless it is truncated where :math:`D` is negligible.

    Parameters
    ----------
    r : array_like
        Distances, ``>= 0``.
    a : float, optional
        Decay rate (> 0); Blinn writes :math:`a = -B/R^2` with blobbiness
        :math:`B < 0`.
    b : float, optional
        Height at the centre (> 0).

    Returns
    -------
    numpy.ndarray

    Raises
    ------
    ValueError
        If ``a`` or ``b`` is not positive or a distance is negative.

    References
    ----------
    J. F. Blinn, "A generalization of algebraic surface drawing", ACM Transactions on
    Graphics 1(3), 1982, 235–256.

    Examples
    --------
    >>> float(blinn(0.0, a=2.0, b=3.0))
    3.0
    """
    a = check_positive(a, "a")
    b = check_positive(b, "b")
    r = _distances(r)
    return b * np.exp(-a * r * r)


def blinn_derivative(r, a=1.0, b=1.0):
    """Slope of :func:`blinn`: :math:`D'(r) = -2 a b\\, r\\, e^{-a r^2}`.

    Parameters
    ----------
    r : array_like
        Distances, ``>= 0``.
    a, b : float, optional
        As in :func:`blinn`.

    Returns
    -------
    numpy.ndarray

    Raises
    ------
    ValueError
        If ``a`` or ``b`` is not positive or a distance is negative.

    References
    ----------
    J. F. Blinn, 1982 (see :func:`blinn`).

    Examples
    --------
    >>> float(blinn_derivative(0.0))
    0.0
    """
    a = check_positive(a, "a")
    b = check_positive(b, "b")
    r = _distances(r)
    return -2.0 * a * b * r * np.exp(-a * r * r) + 0.0


def gaussian(r, a):
    """The Gaussian kernel of the notes (高斯函数, a low-pass filter 低通滤波函数).

    .. math:: h(r) = h(\\mathbf P - \\mathbf Q) = \\exp(-a^2 r^2)

    It is the kernel :math:`h` that :func:`~anim_course.implicit_surfaces.convolution.convolution_field`
    convolves with a skeleton.

    Parameters
    ----------
    r : array_like
        Distances, ``>= 0``.
    a : float
        Sharpness (> 0); the kernel falls to :math:`e^{-1}` at :math:`r = 1/a`.

    Returns
    -------
    numpy.ndarray

    Raises
    ------
    ValueError
        If ``a <= 0`` or a distance is negative.

    References
    ----------
    J. Bloomenthal, K. Shoemake, "Convolution surfaces", SIGGRAPH 1991, 251–256.

    Examples
    --------
    >>> round(float(gaussian(1.0, 1.0)), 6)
    0.367879
    """
    a = check_positive(a, "a")
    r = _distances(r)
    return np.exp(-(a * r) ** 2)


def gaussian_derivative(r, a):
    """Slope of :func:`gaussian`: :math:`h'(r) = -2a^2 r\\,e^{-a^2 r^2}`.

    Parameters
    ----------
    r : array_like
        Distances, ``>= 0``.
    a : float
        Sharpness (> 0).

    Returns
    -------
    numpy.ndarray

    Raises
    ------
    ValueError
        If ``a <= 0`` or a distance is negative.

    References
    ----------
    J. Bloomenthal, K. Shoemake, "Convolution surfaces", 1991.

    Examples
    --------
    >>> float(gaussian_derivative(0.0, 2.0))
    0.0
    """
    a = check_positive(a, "a")
    r = _distances(r)
    return -2.0 * a * a * r * np.exp(-(a * r) ** 2) + 0.0


# --------------------------------------------------------------------------------------
# Registry in the normalised distance q = r / R (what metaball_field uses)
# --------------------------------------------------------------------------------------

#: Blinn's kernel inside a metaball field: :math:`e^{-B q^2}` with this blobbiness, chosen
#: so that it equals 1/2 at :math:`q = 1/2` like Wyvill's polynomial.
BLINN_BLOBBINESS = 4.0 * np.log(2.0)

#: Relative size below which an infinite-support kernel is treated as zero in
#: metaball_field (it then truncates at the radius where the kernel falls below this).
TRUNCATION = 1e-17


def _blinn_q(q):
    return np.exp(-BLINN_BLOBBINESS * q * q)


def _blinn_dq(q):
    return -2.0 * BLINN_BLOBBINESS * q * np.exp(-BLINN_BLOBBINESS * q * q)


def _blinn_g(q):
    return -2.0 * BLINN_BLOBBINESS * np.exp(-BLINN_BLOBBINESS * q * q)


def _gauss_q(q):
    return np.exp(-q * q)


def _gauss_dq(q):
    return -2.0 * q * np.exp(-q * q)


def _gauss_g(q):
    return -2.0 * np.exp(-q * q)


@dataclass(frozen=True)
class Kernel:
    """A kernel in the normalised distance :math:`q = r/R`, with :math:`f(0) = 1`.

    Attributes
    ----------
    name : str
    f : callable
        :math:`f(q)`.
    df : callable
        :math:`\\mathrm{d}f/\\mathrm{d}q`.
    df_over_q : callable
        :math:`f'(q)/q` (finite at :math:`q = 0`), used for gradients.
    support : float
        :math:`f(q) = 0` (or below :data:`TRUNCATION`) for :math:`q \\ge` support.
    compact : bool
        True when the support is exact (Wyvill, Nishimura), False when it is a
        truncation of an infinite tail (Blinn, Gaussian).
    f_q2 : callable or None
        :math:`f` as a function of :math:`q^2` on :math:`[0, \\text{support}^2]` when that
        needs no square root (Wyvill: only even powers).
    """

    name: str
    f: Callable
    df: Callable
    df_over_q: Callable
    support: float
    compact: bool
    f_q2: Callable | None = None


#: name -> :class:`Kernel`
KERNELS = {
    "wyvill": Kernel("wyvill", _wyvill_q, _wyvill_dq, _wyvill_g, 1.0, True, _wyvill_q2),
    "nishimura": Kernel("nishimura", _nishimura_q, _nishimura_dq, _nishimura_g, 1.0, True),
    "blinn": Kernel("blinn", _blinn_q, _blinn_dq, _blinn_g,
                    float(np.sqrt(-np.log(TRUNCATION) / BLINN_BLOBBINESS)), False),
    "gaussian": Kernel("gaussian", _gauss_q, _gauss_dq, _gauss_g,
                       float(np.sqrt(-np.log(TRUNCATION))), False),
}


def kernel_names() -> list[str]:
    """Names accepted as ``kernel=`` by the metaball field functions.

    Returns
    -------
    list of str

    Examples
    --------
    >>> kernel_names()
    ['wyvill', 'nishimura', 'blinn', 'gaussian']
    """
    return list(KERNELS)
