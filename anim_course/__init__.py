"""anim_course: the library behind the Computer Animation (计算机动画) notebooks.

Each lecture has a sub-package (``anim_course.blending``, ``anim_course.cloth``, …) whose
functions carry the lecture's symbols. Nothing heavy is imported here: ``import
anim_course.cloth`` loads numpy and scipy only, and display code lives in
``anim_course.ui`` and the ``widgets`` module of each topic.
"""

__version__ = "0.1.0"

__all__ = ["__version__"]
