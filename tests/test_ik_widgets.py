"""The notebook's panels: they build, react to their controls and report diagnostics."""

import numpy as np
import pytest

pytest.importorskip("ipywidgets")

from anim_course.ik import arm_mesh, bind, face_model, load_walk  # noqa: E402
from anim_course.ik import widgets as ikw  # noqa: E402


def test_fk_explorer_reports_the_end_effector():
    e = ikw.fk_explorer([1.0, 1.0])
    assert e.last_error is None
    e.set(theta1=0.0, theta2=0.0)  # straight arm: singular, the readout warns
    assert "[2.0, 0.0]" in e.readout.widget.value and "singular" in e.readout.widget.value


def test_ik_explorer_statuses():
    e = ikw.ik_explorer([1.0, 0.8, 0.6])
    assert e.readout.widget.value.count("converged") == 3
    e.set(x=3.0, y=0.0)
    assert e.last_error is None and "out of reach" in e.readout.widget.value


def test_ccd_stepper_moves_one_joint_per_step():
    s = ikw.CCDStepper([1.0, 0.8, 0.6])
    e0 = s.errors[0]
    s.step()
    assert s.moves == 1 and "joint just turned</b> = <code>3" in s.readout.widget.value
    s.step(5)
    assert s.errors[-1] < e0
    s.reset()
    assert s.moves == 0 and len(s.errors) == 1


def test_face_ik_explorer_keeps_the_sum():
    face = face_model(spacing=0.15)
    e = ikw.face_ik_explorer(face)
    e.set(smile=1.0, jaw=0.5, brow=0.5)
    assert e.last_error is None
    assert "1.000000000000000" in e.readout.widget.value


def test_skinning_explorer_warns_about_the_candy_wrapper():
    pytest.importorskip("pyvista")
    arm = arm_mesh(n_around=16, n_along=21)
    b = bind(arm.vertices, arm.rest_transforms, arm.heads, arm.tails, arm.faces)
    e = ikw.skinning_explorer(arm, b, window_size=(160, 120))
    e.set(bend=0, twist=180)
    assert e.last_error is None and "candy" in e.readout.widget.value


def test_static_figures_build():
    fig, res = ikw.straight_chain_figure()
    assert len(fig.axes) == 5 and res["CCD + small rotation"].converged
    assert len(ikw.ccd_sweep_figure([1.0, 1.0]).axes) == 3
    m = load_walk()
    assert len(ikw.walk_figure(m, frames=(0, 20)).axes) == 2
    e = ikw.walk_explorer(m)
    e.set(frame=7)
    assert e.last_error is None and "0.233" in e.readout.widget.value
    assert np.isfinite(len(ikw.face_figure(face_model(spacing=0.2)).axes))
