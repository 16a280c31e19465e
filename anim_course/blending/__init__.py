"""2D shape blending (二维形状渐变), lecture 03.

Two sub-problems: vertex correspondence (顶点对应问题) – which vertex of A goes to which
vertex of B – and the vertex path (顶点插值问题) – how each vertex travels. This package
solves the path problem intrinsically (turtle geometry + edge tweaking with Lagrange
multipliers) and offers helpers for the correspondence problem.

Examples
--------
>>> import numpy as np
>>> from anim_course.blending import intrinsic_blend, regular_polygon
>>> A = regular_polygon(5, 1.0)
>>> bool(np.allclose(intrinsic_blend(A, A, 0.5), A))
True
"""

from .correspondence import align_start, best_start, check_pair, orient, resample_polygon
from .intrinsic import (
    BlendSteps,
    LagrangeSystem,
    blend_steps,
    edge_tweaks,
    interpolate_turtle,
    intrinsic_blend,
    linear_blend,
    tweak_system,
)
from .shapes import arm, polygon_area, regular_polygon, rotate, short_edge_pair, star
from .turtle import Turtle, edge_directions, from_turtle, signed_area, to_turtle, wrap_angle

__all__ = [
    "Turtle", "to_turtle", "from_turtle", "edge_directions", "signed_area", "wrap_angle",
    "interpolate_turtle", "tweak_system", "edge_tweaks", "blend_steps", "intrinsic_blend",
    "linear_blend", "LagrangeSystem", "BlendSteps",
    "resample_polygon", "best_start", "align_start", "orient", "check_pair",
    "regular_polygon", "rotate", "arm", "star", "short_edge_pair", "polygon_area",
]
