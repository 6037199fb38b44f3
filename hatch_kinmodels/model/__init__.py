"""The robot model: frozen dataclasses that every later stage works from.

``robot`` holds the tree of links and joints, ``transforms`` the numeric rigid-body
maths the loaders and the model share, ``views`` the plain-text joint table and tree.
Nothing here knows a file format or sympy.
"""

from .robot import (
    JOINT_TYPES,
    MOVABLE_TYPES,
    Chain,
    Joint,
    Link,
    Mimic,
    RobotModel,
    Selection,
)
from .transforms import Frame

__all__ = [
    "JOINT_TYPES",
    "MOVABLE_TYPES",
    "Chain",
    "Frame",
    "Joint",
    "Link",
    "Mimic",
    "RobotModel",
    "Selection",
]
