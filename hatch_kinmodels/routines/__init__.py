"""Routines: what each generated function computes, between derivation and printers.

``routine`` defines the target-independent Routine (arguments, outputs, bindings,
docstring); ``model`` builds the routines and constants of a robot's model module
from its derivation, with the passes applied, so that printers only print.
"""

from .model import ModelFunction, ModelModule, SeedGravity, SeedPose, model_module
from .routine import Argument, Doc, DocEntry, Output, Routine

__all__ = [
    "Argument",
    "Doc",
    "DocEntry",
    "ModelFunction",
    "ModelModule",
    "Output",
    "Routine",
    "SeedGravity",
    "SeedPose",
    "model_module",
]
