"""grasp stage: the WSGS box grasp (eq. 12-15) and what it misses, candidate ranking,
collision and contact checks, place-pose search."""

from saygrasp.grasp.options import GraspOptions
from saygrasp.grasp.plan import GraspPlan, plan_grasps
from saygrasp.core.grasp import Grasp

__all__ = ["Grasp", "GraspOptions", "GraspPlan", "plan_grasps"]
