"""The body model's headline numbers (app:modelparameters, app:components, eq:tilt)."""

from __future__ import annotations

import json
from dataclasses import asdict, dataclass

import numpy as np

from . import _checks
from .body import BodyLike, resolve_body
from .body.geometry import rest_shape

__all__ = ["ModelSummary", "model_summary"]


@dataclass(frozen=True)
class ModelSummary:
    """I_s (layout UU), J_t (twist position DU, principal frame), p at DU, the tilts X and Y and a_0..a_7."""

    mass: float
    layout_inertia: tuple[float, float, float]
    twist_inertia: tuple[float, float, float]
    twist_angle: float
    tilt_x: float
    tilt_y: float
    constants: tuple[float, ...]

    def to_dict(self) -> dict:
        return asdict(self)

    def to_json(self, indent: int | None = 2) -> str:
        """The summary as JSON; `indent` is None (one line) or 0..64 spaces."""
        return json.dumps(self.to_dict(), indent=_checks.indent(indent))

    def to_text(self) -> str:
        def diag(v):
            return "diag(" + ", ".join(f"{x:.4f}" for x in v) + ")"

        a = ", ".join(f"a{k} = {x:.3f}" for k, x in enumerate(self.constants))
        return "\n".join(
            [
                f"mass M        = {self.mass:.3f} kg",
                f"I_s (UU)      = {diag(self.layout_inertia)} kg m^2",
                f"J_t (DU)      = {diag(self.twist_inertia)} kg m^2",
                f"p (DU)        = {self.twist_angle:.5f} rad",
                f"X (LU tilt)   = {self.tilt_x:.5f} rad",
                f"Y (HL tilt)   = {self.tilt_y:.5f} rad",
                f"app:components: {a}",
            ]
        )


def model_summary(body: BodyLike = None) -> ModelSummary:
    """The model's I_s, J_t, p(DU), X = -Theta(LU), Y = Theta(HL) and a_0..a_7 (default: Frohlich's athlete)."""
    body = resolve_body(body)
    layout = np.diag(body.inertia(*rest_shape("UU")))
    p, twist = body.principal(*rest_shape("DU"))
    return ModelSummary(
        mass=body.mass,
        layout_inertia=tuple(float(x) for x in layout),
        twist_inertia=tuple(float(x) for x in twist),
        twist_angle=float(p),
        tilt_x=-body.tilt("LU"),
        tilt_y=body.tilt("HL"),
        constants=tuple(float(x) for x in body.abduction_constants()),
    )
