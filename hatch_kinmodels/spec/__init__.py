"""Robot specs and the build hook table, validated once into frozen dataclasses.

``robot`` holds the robot's options table (:class:`RobotSpec`) and reads a robot table
into it, ``hook`` the hook table's (:class:`HookConfig`) and its one reading, ``paths``
the rules of paths in specs, ``fields`` the options-table machinery both tables are
made of (keys, readers, canonical entries and README rows on each field). Everything is
checked here, before any description is read: unknown keys (with a suggestion), wrong
types (naming the full key path), missing or contradictory sources, robot names, model
kinds, tcp and gravity vectors, DH tables. Every problem is a :class:`SpecError` whose
message is one line naming the file and the key.
"""

from ..derive.request import DEFAULT_GRAVITY
from ..options import PLUGIN_NAME, read_toml
from .hook import (
    DEFAULT_SPECS,
    HOOK_KEYS,
    HookConfig,
    collect_robots,
    hook_packages,
    load_hook_config,
    read_hook_config,
    strip_hatchling_keys,
)
from .paths import OUTSIDE_HINT, display_path
from .robot import MODEL_KINDS, ROBOT_KEYS, RobotSpec, load_spec_file, parse_robot

__all__ = [
    "DEFAULT_GRAVITY",
    "DEFAULT_SPECS",
    "HOOK_KEYS",
    "MODEL_KINDS",
    "OUTSIDE_HINT",
    "PLUGIN_NAME",
    "ROBOT_KEYS",
    "HookConfig",
    "RobotSpec",
    "collect_robots",
    "display_path",
    "hook_packages",
    "load_hook_config",
    "load_spec_file",
    "parse_robot",
    "read_hook_config",
    "read_toml",
    "strip_hatchling_keys",
]
