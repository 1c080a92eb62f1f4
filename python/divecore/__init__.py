"""divecore: geometric mechanics of twisting somersaults (Tong & Dullin, "A New Twisting Somersault - 513XD")."""

from ._core import (
    Body,
    RigidOrbit,
    Segment,
    __version__,
    abduction_inertia,
    abduction_momentum_coefficients,
    ellipe,
    ellipf,
    ellipj,
    ellipk,
    ellippi,
    energy,
    period,
    principal_axes,
    rotation_x,
    solid_angle,
)
from .model import ModelSummary, model_summary

__all__ = [
    "Body",
    "ModelSummary",
    "RigidOrbit",
    "Segment",
    "__version__",
    "abduction_inertia",
    "abduction_momentum_coefficients",
    "ellipe",
    "ellipf",
    "ellipj",
    "ellipk",
    "ellippi",
    "energy",
    "model_summary",
    "period",
    "principal_axes",
    "rotation_x",
    "solid_angle",
]
