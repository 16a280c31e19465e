"""Crowds (群体动画): boids, Reynolds steering, Helbing social force, VO / RVO / ORCA.

Lectures 07–09. Modules:

* :mod:`~anim_course.crowds.vehicle` – the vehicle model shared by boids and steering;
* :mod:`~anim_course.crowds.boids` – Reynolds' flocking rules with priority combination;
* :mod:`~anim_course.crowds.steering` – seek, flee, arrival, pursuit, evasion, wander,
  obstacle avoidance, path following, flow-field following, leader following;
* :mod:`~anim_course.crowds.social_force` – Helbing's social-force model, evacuation and
  counter-flow scenes;
* :mod:`~anim_course.crowds.velocity_obstacles` – VO and RVO cones, the sampling solver;
* :mod:`~anim_course.crowds.orca` – ORCA half-planes and the linear program;
* :mod:`~anim_course.crowds.simulate` – scenes and one loop for all navigation methods.

Display code lives in :mod:`anim_course.crowds.widgets` only.
"""

from .velocity_obstacles import (VelocityObstacle, velocity_obstacle,
                                 reciprocal_velocity_obstacle, in_velocity_obstacle,
                                 time_to_collision, select_velocities_sampling)
from .orca import orca_half_planes, solve_velocity_lp, orca_velocities
from .simulate import (circle_scenario, crossing_scenario, simulate, SimulationResult,
                       count_sign_reversals, min_pairwise_distance, project_positions)
from .social_force import (SocialForceParams, social_forces, social_force_step,
                           room_scenario, evacuate, corridor, lane_order)
