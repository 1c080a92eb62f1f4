"""Frohlich's model rebuilt from the twelve parts of the paper's tab:dimensions.

``frohlich_parts()`` places the parts (solids of ``divecore.body.solids``) in construction frames,
stating every placement assumption the paper leaves open; ``frohlich_from_parts()`` combines them
into the paper's three segments (trunk, left_arm, right_arm).
"""

from __future__ import annotations

from typing import Any

import numpy as np

from .. import _checks
from .._core import Body
from .solids import Cuboid, Cylinder, Sphere, combine, segment_from_parts

__all__ = ["FROHLICH_TABLE", "MAX_PLACEMENT", "frohlich_from_parts", "frohlich_parts"]

#: tab:dimensions of the paper: part -> (mass kg, solid, dimensions in m)
FROHLICH_TABLE: dict[str, tuple[float, str, tuple[float, ...]]] = {
    "head": (5.575, "sphere", (0.11,)),
    "torso": (32.400, "cuboid", (0.18, 0.30, 0.60)),
    "left thigh": (8.650, "cylinder", (0.08, 0.43)),
    "right thigh": (8.650, "cylinder", (0.08, 0.43)),
    "left lower leg": (4.086, "cylinder", (0.055, 0.43)),
    "right lower leg": (4.086, "cylinder", (0.055, 0.43)),
    "left foot": (1.436, "sphere", (0.07,)),
    "right foot": (1.436, "sphere", (0.07,)),
    "left upper arm": (2.356, "cylinder", (0.05, 0.30)),
    "left forearm": (1.781, "cylinder", (0.045, 0.28)),
    "left hand": (0.523, "sphere", (0.05,)),
    "right upper arm": (2.356, "cylinder", (0.05, 0.30)),
    "right forearm": (1.781, "cylinder", (0.045, 0.28)),
    "right hand": (0.523, "sphere", (0.05,)),
}


MAX_PLACEMENT = 10.0  # metres: a part further than this from its frame's origin is not an athlete


def frohlich_parts(
    *,
    leg_offset: float = 0.08,
    arm_offset: float = 0.20,
    shoulder_drop: float = 0.05,
    arm_gap: float = 0.05,
) -> dict[str, Any]:
    """Frohlich's parts (tab:dimensions, masses as given, uniform density implied by mass and size)
    placed in construction frames, with the placement assumptions the paper leaves open:

    Trunk frame (x forward, y to the athlete's left, z up; origin at the torso's centre):
      * torso: cuboid 18 x 30 x 60 cm with the 18 cm depth along x, the 30 cm width along y and
        the 60 cm height along z (the only orientation that gives I_b,x > I_b,y as in Appendix A);
      * head: sphere r = 11 cm resting on the torso's top, centre (0, 0, 0.30 + 0.11);
      * thighs (cylinders r = 8 cm, 43 cm, axis z) hanging from the torso's bottom face, axes at
        y = +-``leg_offset`` (default 8 cm: the legs touch at the midline), centres at z = -0.515;
      * lower legs (r = 5.5 cm, 43 cm) coaxial below the thighs, centres at z = -0.945;
      * feet: spheres r = 7 cm directly below the lower legs (no forward offset), centres at
        z = -1.23, so that the height is 0.22 + 0.60 + 0.86 + 0.14 = 1.82 m as the caption says;
      * all parts on the body's mid-plane x = 0 (no forward/backward offsets).
    Arm frames (hanging, arms down, DD; origin at the shoulder joint, z up along the arm):
      * upper arm (r = 5 cm, 30 cm), forearm (r = 4.5 cm, 28 cm), hand (sphere r = 5 cm) coaxial and
        stacked end to end, the upper arm's proximal end ``arm_gap`` below the joint;
      * shoulder joints at (0, +-``arm_offset``, 0.30 - ``shoulder_drop``) in the trunk frame.
    The paper's J vectors are reproduced only with arm_offset = 0.20 (torso half-width + arm
    radius), shoulder_drop = 0.05 and arm_gap = 0.05 (one arm radius each): the joint 5 cm below
    the torso's top and 5 cm above the upper arm's end. The "natural" choice (joint at the torso's
    top edge, arm hanging from it: shoulder_drop = arm_gap = 0) gives J_b^l,z = 0.5696 and
    J_l^b,z = 0.3147 instead of 0.5196 and 0.3647; the inertias I~_b, I~_l do not depend on these.

    Returns {"trunk": [...], "left_arm": [...], "right_arm": [...], "joints": {"left_arm":
    trunk-frame point, "right_arm": ...}}; each arm's construction frame has the joint at the
    origin. Each placement is a length in [-MAX_PLACEMENT, MAX_PLACEMENT] metres."""
    for name, value in (("leg_offset", leg_offset), ("arm_offset", arm_offset), ("shoulder_drop", shoulder_drop),
                        ("arm_gap", arm_gap)):
        _checks.bounded(name, value, -MAX_PLACEMENT, MAX_PLACEMENT)
    T = FROHLICH_TABLE
    trunk = [
        Sphere(T["head"][2][0], mass=T["head"][0], position=(0, 0, 0.30 + 0.11)),
        Cuboid(*T["torso"][2], mass=T["torso"][0]),
    ]
    for side, s in (("left", 1.0), ("right", -1.0)):
        m, _, (r, h) = T[f"{side} thigh"]
        trunk.append(Cylinder(r, h, mass=m, position=(0, s * leg_offset, -0.30 - h / 2)))
        m2, _, (r2, h2) = T[f"{side} lower leg"]
        trunk.append(Cylinder(r2, h2, mass=m2, position=(0, s * leg_offset, -0.30 - h - h2 / 2)))
        m3, _, (r3,) = T[f"{side} foot"]
        trunk.append(Sphere(r3, mass=m3, position=(0, s * leg_offset, -0.30 - h - h2 - r3)))
    out: dict[str, Any] = {"trunk": trunk, "joints": {}}
    for side, s in (("left", 1.0), ("right", -1.0)):
        mu, _, (ru, hu) = T[f"{side} upper arm"]
        mf, _, (rf, hf) = T[f"{side} forearm"]
        mh, _, (rh,) = T[f"{side} hand"]
        z0 = -arm_gap
        out[f"{side}_arm"] = [
            Cylinder(ru, hu, mass=mu, position=(0, 0, z0 - hu / 2)),
            Cylinder(rf, hf, mass=mf, position=(0, 0, z0 - hu - hf / 2)),
            Sphere(rh, mass=mh, position=(0, 0, z0 - hu - hf - rh)),
        ]
        out["joints"][f"{side}_arm"] = np.array([0.0, s * arm_offset, 0.30 - shoulder_drop])
    return out


def frohlich_from_parts(**placement: float) -> Body:
    """The paper's three-segment body (trunk, left_arm, right_arm; coordinates alpha_l, alpha_r;
    R_l = R_x(alpha_l), R_r = R_x(-alpha_r)) rebuilt from the unrounded parts of tab:dimensions.
    Keyword arguments are the placement parameters of ``frohlich_parts``. Segment inertias are
    full tensors (here diagonal up to round-off, since every part lies on the mid-planes)."""
    parts = frohlich_parts(**placement)
    _, Cb, _ = combine(parts["trunk"])
    segs = [segment_from_parts("trunk", parts["trunk"])]
    for k, (name, direction) in enumerate((("left_arm", 1.0), ("right_arm", -1.0))):
        joint_b = parts["joints"][name]
        segs.append(
            segment_from_parts(
                name,
                parts[name],
                joint=(0.0, 0.0, 0.0),
                parent=0,
                joint_on_parent=joint_b - Cb,
                axis=(1.0, 0.0, 0.0),
                direction=direction,
                coordinate=k,
            )
        )
    return Body(segs, ["alpha_l", "alpha_r"])
