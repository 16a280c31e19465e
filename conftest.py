"""Test configuration shared by the library, doctest and notebook tests.

``ANIM_COURSE_TESTING=1`` is inherited by the kernels nbval starts, so notebooks pick the
static PyVista backend (a PNG, the same on every run). Without a display, VTK is told to
use EGL so it never probes for an X server.
"""

import os

os.environ.setdefault("ANIM_COURSE_TESTING", "1")
if not os.environ.get("DISPLAY"):
    os.environ.setdefault("VTK_DEFAULT_OPENGL_WINDOW", "vtkEGLRenderWindow")

collect_ignore_glob = ["site/*", "build/*", ".venv/*"]
