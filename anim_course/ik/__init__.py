"""Kinematics and characters (lectures 10–12, IK1–IK3): notebook ``05_ik``.

* :mod:`.skeleton` – chains of hinge joints and joint trees; forward kinematics
  (正向运动学) by depth-first traversal.
* :mod:`.jacobian` – the Jacobian and Jacobian IK (逆向雅克比): inverse, pseudo-inverse,
  transpose, damped least squares.
* :mod:`.ccd` – cyclic coordinate descent (循环坐标下降法) with joint limits and the
  straight-chain fix; FABRIK for comparison.
* :mod:`.bvh` – BVH motion files (read, write, play back) and the shipped walk cycle.
* :mod:`.mocap` – the motion-capture pipeline (运动捕获流水线) on synthetic data.
* :mod:`.skinning` – skeleton binding, linear blend skinning (顶点混合) and dual-quaternion
  skinning.
* :mod:`.blendshapes` – blend shapes (sum-to-one and delta forms) and face IK.
* :mod:`.meshes` – generated arm and face meshes for the demos.

Display code is in :mod:`anim_course.ik.widgets` (not imported here).
"""

from .skeleton import (Chain, Skeleton, chain_fk, chain_frames, euler_matrix, fk,
                       planar_chain, random_chain, rotation_matrix, spatial_chain)
from .jacobian import METHODS, IKResult, ik_step, jacobian, jacobian_fd, solve_jacobian
from .ccd import ccd_steps, is_straight, solve_ccd, solve_fabrik

__all__ = [
    "Chain", "Skeleton", "chain_fk", "chain_frames", "euler_matrix", "fk", "planar_chain",
    "random_chain", "rotation_matrix", "spatial_chain",
    "METHODS", "IKResult", "ik_step", "jacobian", "jacobian_fd", "solve_jacobian",
    "ccd_steps", "is_straight", "solve_ccd", "solve_fabrik",
]

from .skinning import (Binding, automatic_weights, bind, bone_distances, check_weights, dqs,
                       dual_quaternion_to_transform, lbs, mesh_volume, rigid_weights,
                       transform_to_dual_quaternion, translation)
from .blendshapes import FaceIKResult, blend, blend_delta, delta_to_sum, face_ik
from .meshes import (ArmMesh, FaceModel, arm_mesh, arm_pose, face_model, radial_distance,
                     ring_radii)

__all__ += [
    "Binding", "automatic_weights", "bind", "bone_distances", "check_weights", "dqs",
    "dual_quaternion_to_transform", "lbs", "mesh_volume", "rigid_weights",
    "transform_to_dual_quaternion", "translation",
    "FaceIKResult", "blend", "blend_delta", "delta_to_sum", "face_ik",
    "ArmMesh", "FaceModel", "arm_mesh", "arm_pose", "face_model", "radial_distance", "ring_radii",
]

from .bvh import WALK_PATH, Motion, load_walk, read_bvh, walk_cycle, write_bvh
from . import mocap

__all__ += ["WALK_PATH", "Motion", "load_walk", "read_bvh", "walk_cycle", "write_bvh", "mocap"]
