"""The drawable geometry of a body: where every segment is, from the core's `Body.pose`.

Each segment B_i is drawn as its *equivalent uniform ellipsoid*: the solid ellipsoid of mass m_i
whose principal moments are the segment's own (``Segment.inertia``, in F_i), i.e. semi-axes

    a_x^2 = 5 / (2 m) (I_y + I_z - I_x),  a_y^2 = 5 / (2 m) (I_x + I_z - I_y),
    a_z^2 = 5 / (2 m) (I_x + I_y - I_z),

centred at C_i with axes R_i e_k. This uses only what the dynamics uses (mass, centre of mass,
principal moments; sec:model), so it works for any `Body`. R_i and C_i come from `Body.pose`, which
composes the rotations along the tree exactly as the dynamics does: a point x of segment i (in F_i)
is at C_i + R_i x in F_C, and the joint condition eq:jointcond, C_p + R_p J~_p^i = C_i + R_i J~_i^p,
holds to rounding for every joint.

F_C: x points to the athlete's front (cartwheel axis), y to the athlete's left (somersault axis), z
to the head (twist axis).
"""

from __future__ import annotations

import numpy as np

from .._checks import array, text
from .._core import Body, arm_path

__all__ = ["move_shapes", "pose", "rest_shape", "semi_axes", "shape_code"]


def shape_code(angles) -> str:
    """The arm code of a rest shape of the arms (U up = pi, D down = 0), or '' if it is none."""
    letters = []
    for a in angles:
        if a == np.pi:
            letters.append("U")
        elif a == 0.0:
            letters.append("D")
        else:
            return ""
    return "".join(letters)


def rest_shape(code: str) -> np.ndarray:
    """(alpha_l, alpha_r) of a rest code such as "DU" (left down, right up), from the core's `arm_path`."""
    code = text("shape", code)
    start, end = arm_path(code)
    if not np.array_equal(start, end):
        raise ValueError(f"shape = {code!r} is a move (H or L), not a rest shape: use two letters of U, D")
    return np.asarray(start, dtype=float)


def move_shapes(code: str) -> tuple[str, str]:
    """Start and end rest codes of the arm code `code` (left letter first), from the core's `arm_path`:
    U stays up, D stays down, H is raised (D -> U), L is lowered (U -> D). E.g. "LU" -> ("UU", "DU")."""
    start, end = arm_path(text("code", code))
    return shape_code(start), shape_code(end)


def semi_axes(segment) -> np.ndarray:
    """Semi-axes (m) along the segment's own x, y, z of the uniform solid ellipsoid with the segment's
    mass and principal moments: a_x^2 = 5 / (2 m) (I_y + I_z - I_x), and cyclically."""
    moments = np.diag(np.asarray(segment.inertia, dtype=float))
    sq = 5.0 / (2.0 * float(segment.mass)) * (moments.sum() - 2.0 * moments)
    if np.any(sq <= 0):
        raise ValueError(f"segment {segment.name!r}: moments {moments} violate the triangle inequality")
    return np.sqrt(sq)


def _angles(body: Body, shape) -> tuple[str, np.ndarray]:
    if isinstance(shape, str):
        return shape, rest_shape(shape)
    angles = array("shape", shape, (body.shape_dimension,))
    return "(" + ", ".join(f"{a:.3g}" for a in angles) + ")", angles


def pose(body: Body, shape="DU") -> dict:
    """The geometry of `body` in `shape` (a rest code such as "DU", or one angle per coordinate) in F_C.

    ``shape`` (the angles), ``name``, ``names`` (of the segments); ``centres`` (n, 3) C_i and
    ``rotations`` (n, 3, 3) R_i from `Body.pose`; ``semi_axes`` (n, 3); ``joints``: one dict per
    non-root segment i with ``child``, ``parent``, ``vector_parent`` = R_p J~_p^i, ``vector_self`` =
    R_i J~_i^p, ``from_parent`` = C_p + R_p J~_p^i and ``from_self`` = C_i + R_i J~_i^p (the same point,
    eq:jointcond).
    """
    if not isinstance(body, Body):
        raise TypeError(f"body must be a divecore.Body, got {type(body).__name__}")
    name, angles = _angles(body, shape)
    rotations, centres = (np.asarray(a, dtype=float) for a in body.pose(*angles))
    segments = list(body.segments)
    joints = []
    for i, s in enumerate(segments):
        if s.parent < 0:
            continue
        p = s.parent
        vp = rotations[p] @ np.asarray(s.joint_on_parent, dtype=float)
        vs = rotations[i] @ np.asarray(s.joint_on_self, dtype=float)
        joints.append({"child": i, "parent": p, "vector_parent": vp, "vector_self": vs,
                       "from_parent": centres[p] + vp, "from_self": centres[i] + vs})
    return {"shape": tuple(float(a) for a in angles), "name": name, "names": [s.name for s in segments],
            "centres": centres, "rotations": rotations,
            "semi_axes": np.array([semi_axes(s) for s in segments]), "joints": joints}
