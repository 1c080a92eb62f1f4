"""Body models beyond Appendix A: segments from primitive solids, Frohlich's twelve parts, body files.

Everything here is pure Python + numpy and produces the compiled core's ``divecore.Segment`` and
``divecore.Body``. SI units throughout (kg, m, kg m^2).

Primitive solids
----------------
``Sphere(radius)``, ``Cuboid(x, y, z)``, ``Cylinder(radius, length, axis='z')``,
``TruncatedCone(r0, r1, length, axis='z')``, ``Stadium(radius, thickness, length, axis='z')`` (a
stadium cross-section extruded) and ``StadiumSolid(r0, t0, r1, t1, length, axis='z')`` (Yeadon's
stadium-to-stadium frustum). Each takes exactly one of ``mass=`` or ``density=`` and a placement:
``position`` is the solid's *geometric centre* in the segment (construction) frame -- the centre of
a sphere or cuboid, the mid-point of the axis of a cylinder, cone or stadium solid -- and
``rotation`` (3x3, solid frame -> segment frame) is optional. For the solids of revolution / the
stadium solids ``axis`` ('x', 'y' or 'z') names the segment axis along which the solid's own z axis
runs before ``rotation`` is applied. The r0 (t0) end is at -length/2 along the axis, the r1 (t1)
end at +length/2, so a cone's centre of mass is *not* at ``position``.

Each solid has ``volume``, ``mass``, ``density``, ``centre_of_mass`` (segment frame), ``inertia``
(3x3 about the centre of mass, segment axes) and ``contains(points)`` (for numerical checks).
Stadium convention (Yeadon 1990): a rectangle 2t (along the solid's x) by 2r (along y) with
semicircles of radius r on its two short sides; its area is 4 r t + pi r^2.

``combine(parts)`` adds parts by the parallel-axis theorem; ``segment_from_parts`` turns parts into
a ``divecore.Segment`` whose frame is the construction frame translated to the centre of mass (the
*full* inertia tensor is kept, axes parallel to the construction frame; ``principal=True`` only
checks that those axes are principal and drops round-off off-diagonals).

Frohlich's model
----------------
``frohlich_parts()`` and ``frohlich_from_parts()`` rebuild the paper's three segments from the
twelve parts of tab:dimensions (see ``frohlich_parts`` for every placement assumption).

Body files
----------
``body_to_dict``, ``body_from_dict``, ``save_body``, ``load_body``, ``validate_body_dict`` and the
JSON schema ``BODY_SCHEMA``; ``resolve_body(spec)`` turns None / "frohlich" / a path / a dict / a
Body into a Body. The file format is described in ``BODY_SCHEMA`` and in ``body_from_dict``.
"""

from __future__ import annotations

import abc
import json
import math
import numbers
import os
from typing import Any, Iterable, Mapping, Sequence, Union

import numpy as np

from . import _checks
from ._core import Body, Segment

__all__ = [
    "BODY_SCHEMA",
    "BODY_FORMAT",
    "BODY_FORMAT_VERSION",
    "Cuboid",
    "Cylinder",
    "FROHLICH_TABLE",
    "MASS_UNITS",
    "LENGTH_UNITS",
    "INERTIA_UNITS",
    "NAMED_BODIES",
    "Solid",
    "Sphere",
    "Stadium",
    "StadiumSolid",
    "TruncatedCone",
    "body_from_dict",
    "body_to_dict",
    "combine",
    "frohlich_from_parts",
    "frohlich_parts",
    "load_body",
    "resolve_body",
    "save_body",
    "segment_from_parts",
    "validate_body_dict",
]

_AXES = {"x": 0, "y": 1, "z": 2}


def _axis_rotation(axis: str) -> np.ndarray:
    """Rotation taking the solid's own z axis onto the segment axis ``axis`` (right-handed)."""
    if axis == "z":
        return np.eye(3)
    if axis == "x":  # solid z -> segment x, solid x -> segment y, solid y -> segment z
        return np.array([[0.0, 0.0, 1.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0]])
    if axis == "y":  # solid z -> segment y, solid x -> segment z, solid y -> segment x
        return np.array([[0.0, 1.0, 0.0], [0.0, 0.0, 1.0], [1.0, 0.0, 0.0]])
    raise ValueError(f"axis: must be 'x', 'y' or 'z', got {axis!r}")


def _positive(name: str, value: float, allow_zero: bool = False) -> float:
    if isinstance(value, (bool, np.bool_)) or not isinstance(value, numbers.Real):
        raise TypeError(f"{name}: must be a real number, got {type(value).__name__}")
    v = float(value)
    if not math.isfinite(v) or v < 0 or (v == 0 and not allow_zero):
        raise ValueError(f"{name}: must be a finite {'non-negative' if allow_zero else 'positive'} number, got {value!r}")
    return v


class Solid(abc.ABC):
    """A uniform solid with a placement. Subclasses give the volume, the centre of mass and the
    inertia per unit density in the solid's own frame (origin at the geometric centre)."""

    def __init__(self, *, mass=None, density=None, position=(0.0, 0.0, 0.0), rotation=None, axis="z"):
        if (mass is None) == (density is None):
            raise ValueError(f"{type(self).__name__}: give exactly one of mass= or density=")
        self._R0 = _axis_rotation(axis) if self._has_axis else np.eye(3)
        if not self._has_axis and axis != "z":
            raise ValueError(f"{type(self).__name__}: axis= applies only to solids with an axis")
        R = np.eye(3) if rotation is None else np.asarray(rotation, dtype=float)
        if R.shape != (3, 3) or not np.allclose(R @ R.T, np.eye(3), atol=1e-12) or np.linalg.det(R) < 0:
            raise ValueError("rotation: must be a proper 3x3 rotation matrix")
        self.rotation = R @ self._R0  # solid frame -> segment frame
        p = np.asarray(position, dtype=float)
        if p.shape != (3,) or not np.all(np.isfinite(p)):
            raise ValueError(f"position: must be 3 finite numbers, got {position!r}")
        self.position = p
        try:
            vol = self.volume
            inertia = self._local_inertia_unit()
        except OverflowError:
            vol, inertia = math.inf, None
        if not (math.isfinite(vol) and vol > 0) or inertia is None or not np.all(np.isfinite(inertia)):
            raise ValueError(f"{type(self).__name__}: the volume {vol!r} (m^3) and its inertia must be finite and "
                             "positive (dimensions in metres)")
        if mass is not None:
            self.mass = _positive("mass", mass)
            self.density = self.mass / vol
        else:
            self.density = _positive("density", density)
            self.mass = self.density * vol
        if not (math.isfinite(self.mass) and math.isfinite(self.density) and self.mass > 0 and self.density > 0):
            raise ValueError(f"{type(self).__name__}: mass {self.mass!r} kg and density {self.density!r} kg/m^3 "
                             "must be finite and positive")

    _has_axis = False

    # --- to be given by subclasses (own frame, unit density) ---
    @property
    @abc.abstractmethod
    def volume(self) -> float:
        """Volume, m^3."""

    def _local_centre(self) -> np.ndarray:
        return np.zeros(3)

    @abc.abstractmethod
    def _local_inertia_unit(self) -> np.ndarray:
        """Inertia about the centre of mass at unit density, in the solid's own axes."""

    @abc.abstractmethod
    def _local_contains(self, q: np.ndarray) -> np.ndarray:
        """Which of the points q (own axes, about the geometric centre) lie inside."""

    @abc.abstractmethod
    def _local_extent(self) -> np.ndarray:
        """Half-sizes of a bounding box about the geometric centre."""

    # --- public ---
    @property
    def centre_of_mass(self) -> np.ndarray:
        return self.position + self.rotation @ self._local_centre()

    @property
    def inertia(self) -> np.ndarray:
        I = self.density * self._local_inertia_unit()
        I = self.rotation @ I @ self.rotation.T
        return 0.5 * (I + I.T)

    def contains(self, points: ArrayLike) -> np.ndarray:
        """Whether each point (segment frame, (..., 3)) lies in the solid."""
        q = (np.asarray(points, dtype=float) - self.position) @ self.rotation  # R^T (p - c)
        return self._local_contains(q)

    def bounding_box(self) -> tuple[np.ndarray, np.ndarray]:
        """An axis-aligned box (segment frame) containing the solid: (lower, upper)."""
        e = self._local_extent()
        corners = np.array([[sx, sy, sz] for sx in (-1, 1) for sy in (-1, 1) for sz in (-1, 1)]) * e
        c = corners @ self.rotation.T + self.position
        return c.min(axis=0), c.max(axis=0)

    def __repr__(self) -> str:
        return f"{type(self).__name__}(mass={self.mass:.6g}, centre_of_mass={self.centre_of_mass.tolist()})"


ArrayLike = Union[Sequence[float], np.ndarray]


class Sphere(Solid):
    """Uniform ball: I = 2/5 m r^2."""

    def __init__(self, radius, **kw):
        self.radius = _positive("radius", radius)
        super().__init__(**kw)

    @property
    def volume(self):
        return 4.0 / 3.0 * math.pi * self.radius**3

    def _local_inertia_unit(self):
        return np.eye(3) * 0.4 * self.volume * self.radius**2

    def _local_contains(self, q):
        return np.einsum("...i,...i->...", q, q) <= self.radius**2

    def _local_extent(self):
        return np.full(3, self.radius)


class Cuboid(Solid):
    """Uniform box with side x along the segment's x axis (before ``rotation``), y along y, z along z:
    I = m/12 diag(y^2 + z^2, x^2 + z^2, x^2 + y^2)."""

    def __init__(self, x, y, z, **kw):
        self.sides = np.array([_positive("x", x), _positive("y", y), _positive("z", z)])
        super().__init__(**kw)

    @property
    def volume(self):
        return float(np.prod(self.sides))

    def _local_inertia_unit(self):
        a, b, c = self.sides**2
        return self.volume / 12.0 * np.diag([b + c, a + c, a + b])

    def _local_contains(self, q):
        return np.all(np.abs(q) <= self.sides / 2, axis=-1)

    def _local_extent(self):
        return self.sides / 2


class TruncatedCone(Solid):
    """Uniform frustum of a right circular cone, radius r0 at -length/2 and r1 at +length/2 along its
    axis (either radius may be 0). With s = r0^2 + r0 r1 + r1^2: V = pi h s / 3, centre of mass at
    h (r0^2 + 2 r0 r1 + 3 r1^2) / (4 s) from the r0 end, I_axis = 3 m (r0^4 + r0^3 r1 + r0^2 r1^2 +
    r0 r1^3 + r1^4) / (10 s), and the transverse moment about the r0 end's centre
    I_0 = m/4 * (3/5)(r0^4+...+r1^4)/s + m h^2 (r0^2 + 3 r0 r1 + 6 r1^2) / (10 s), shifted to the
    centre of mass by the parallel-axis theorem."""

    _has_axis = True

    def __init__(self, r0, r1, length, **kw):
        self.r0 = _positive("r0", r0, allow_zero=True)
        self.r1 = _positive("r1", r1, allow_zero=True)
        if self.r0 == 0 and self.r1 == 0:
            raise ValueError("r0, r1: at least one radius must be positive")
        if not 0 < self._s < math.inf:
            raise ValueError(f"r0, r1 = {self.r0:g}, {self.r1:g}: r0^2 + r0 r1 + r1^2 underflows or overflows")
        self.length = _positive("length", length)
        super().__init__(**kw)

    @property
    def _s(self):
        return self.r0**2 + self.r0 * self.r1 + self.r1**2

    @property
    def volume(self):
        return math.pi * self.length * self._s / 3.0

    def _zbar(self):  # centre of mass from the r0 end
        a, b = self.r0, self.r1
        return self.length * (a * a + 2 * a * b + 3 * b * b) / (4.0 * self._s)

    def _local_centre(self):
        return np.array([0.0, 0.0, self._zbar() - self.length / 2])

    def _local_inertia_unit(self):
        a, b, h, s = self.r0, self.r1, self.length, self._s
        m = self.volume
        q4 = a**4 + a**3 * b + a * a * b * b + a * b**3 + b**4
        iz = 3.0 * m * q4 / (10.0 * s)
        ix0 = iz / 2.0 + m * h * h * (a * a + 3 * a * b + 6 * b * b) / (10.0 * s)
        ix = ix0 - m * self._zbar() ** 2
        return np.diag([ix, ix, iz])

    def _local_contains(self, q):
        t = (q[..., 2] + self.length / 2) / self.length
        r = self.r0 + (self.r1 - self.r0) * t
        return (t >= 0) & (t <= 1) & (q[..., 0] ** 2 + q[..., 1] ** 2 <= r * r)

    def _local_extent(self):
        r = max(self.r0, self.r1)
        return np.array([r, r, self.length / 2])


class Cylinder(TruncatedCone):
    """Uniform circular cylinder: I_axis = m r^2 / 2, I_transverse = m (3 r^2 + h^2) / 12."""

    def __init__(self, radius, length, axis="z", **kw):
        self.radius = _positive("radius", radius)
        super().__init__(radius, radius, length, axis=axis, **kw)

    def _local_centre(self):
        return np.zeros(3)

    def _local_inertia_unit(self):
        r, h, m = self.radius, self.length, self.volume
        return np.diag([m * (3 * r * r + h * h) / 12.0] * 2 + [m * r * r / 2.0])


class StadiumSolid(Solid):
    """Yeadon's stadium solid: a frustum between the stadium (r0, t0) at -length/2 and the stadium
    (r1, t1) at +length/2 along its axis, r and t linear in between (Yeadon 1990). A stadium (r, t)
    is the rectangle 2t (solid x) by 2r (solid y) with semicircles of radius r on its short sides.

    Exact: the section's area 4 r t + pi r^2 and second moments
    int y^2 dA = 4 t r^3 / 3 + pi r^4 / 4,  int x^2 dA = 4 r t^3 / 3 + pi r^2 t^2 + 8 t r^3 / 3 + pi r^4 / 4
    are polynomials in the axial coordinate; they are integrated exactly as polynomials."""

    _has_axis = True

    def __init__(self, r0, t0, r1, t1, length, **kw):
        self.r0 = _positive("r0", r0, allow_zero=True)
        self.t0 = _positive("t0", t0, allow_zero=True)
        self.r1 = _positive("r1", r1, allow_zero=True)
        self.t1 = _positive("t1", t1, allow_zero=True)
        self.length = _positive("length", length)
        if self.r0 == 0 and self.r1 == 0:
            raise ValueError("r0, r1: at least one radius must be positive")
        super().__init__(**kw)

    def _moments(self):
        """Exact integrals over the solid (unit density, own frame, z from -h/2):
        V, int z, int z^2, int x^2, int y^2."""
        P = np.polynomial.Polynomial
        h = self.length
        u = P([0.0, 1.0])  # axial coordinate from the r0 end
        r = self.r0 + (self.r1 - self.r0) / h * u
        t = self.t0 + (self.t1 - self.t0) / h * u
        area = 4 * r * t + math.pi * r**2
        syy = 4 * t * r**3 / 3 + math.pi * r**4 / 4
        sxx = 4 * r * t**3 / 3 + math.pi * r**2 * t**2 + 8 * t * r**3 / 3 + math.pi * r**4 / 4

        def integral(p):
            q = p.integ()
            return float(q(h) - q(0.0))

        V = integral(area)
        z1 = integral(area * u)
        z2 = integral(area * u * u)
        return V, z1, z2, integral(sxx), integral(syy)

    @property
    def volume(self):
        return self._moments()[0]

    def _local_centre(self):
        V, z1, _, _, _ = self._moments()
        return np.array([0.0, 0.0, z1 / V - self.length / 2])

    def _local_inertia_unit(self):
        V, z1, z2, sxx, syy = self._moments()
        zc2 = z2 - z1 * z1 / V  # int (u - ubar)^2 dV
        return np.diag([syy + zc2, sxx + zc2, sxx + syy])

    def _local_contains(self, q):
        s = (q[..., 2] + self.length / 2) / self.length
        r = self.r0 + (self.r1 - self.r0) * s
        t = self.t0 + (self.t1 - self.t0) * s
        dx = np.maximum(np.abs(q[..., 0]) - t, 0.0)
        return (s >= 0) & (s <= 1) & (dx * dx + q[..., 1] ** 2 <= r * r)

    def _local_extent(self):
        r, t = max(self.r0, self.r1), max(self.t0, self.t1)
        return np.array([r + t, r, self.length / 2])


class Stadium(StadiumSolid):
    """A stadium cross-section (radius r, thickness t: the rectangle 2t by 2r with semicircles of
    radius r) extruded over ``length`` along its axis."""

    def __init__(self, radius, thickness, length, **kw):
        super().__init__(radius, thickness, radius, thickness, length, **kw)
        self.radius, self.thickness = self.r0, self.t0


# ---------------------------------------------------------------------------------------------
# combining parts


def _part_data(p, k: int = 0) -> tuple[float, np.ndarray, np.ndarray]:
    if isinstance(p, Solid):
        return p.mass, p.centre_of_mass, p.inertia
    if isinstance(p, tuple) and len(p) == 3:
        m, c, I = p
    elif all(hasattr(p, a) for a in ("mass", "centre_of_mass", "inertia")):
        m, c, I = p.mass, p.centre_of_mass, p.inertia
    else:
        raise TypeError(f"combine: a part must be a Solid or a (mass, centre, inertia) tuple, got {p!r}")
    where = f"combine: part {k}"
    m = _positive(f"{where} mass", m)
    try:
        c = np.asarray(c, dtype=float)
        I = np.asarray(I, dtype=float)
    except (TypeError, ValueError):
        raise TypeError(f"{where}: the centre and the inertia must be arrays of numbers") from None
    if c.shape != (3,) or not np.all(np.isfinite(c)):
        raise ValueError(f"{where}: the centre must be 3 finite numbers, got {c.tolist()!r}")
    if I.shape != (3, 3) or not np.all(np.isfinite(I)):
        raise ValueError(f"{where}: the inertia must be a finite 3x3 matrix, got shape {I.shape}")
    return m, c, I


def combine(parts: Iterable[Any]) -> tuple[float, np.ndarray, np.ndarray]:
    """(mass, centre of mass, inertia about the centre of mass) of rigidly joined parts, by the
    parallel-axis theorem: I = sum_k (I_k + m_k (|d_k|^2 1 - d_k d_k^T)), d_k = c_k - c.
    A part is a ``Solid`` or a tuple (mass, centre (3,), inertia about that centre (3, 3))."""
    data = [_part_data(p, k) for k, p in enumerate(parts)]
    if not data:
        raise ValueError("combine: no parts")
    M = sum(m for m, _, _ in data)
    if not M > 0:
        raise ValueError("combine: the total mass must be positive")
    with np.errstate(over="ignore", invalid="ignore"):
        C = sum(m * c for m, c, _ in data) / M
        I = np.zeros((3, 3))
        for m, c, Ik in data:
            d = c - C
            I += Ik + m * (d @ d * np.eye(3) - np.outer(d, d))
    if not (math.isfinite(M) and np.all(np.isfinite(C)) and np.all(np.isfinite(I))):
        raise ValueError("combine: the parts' total mass, centre or inertia overflows (masses or distances too large)")
    return float(M), C, 0.5 * (I + I.T)


def segment_from_parts(
    name: str,
    parts: Iterable[Any],
    *,
    joint: ArrayLike | None = None,
    parent: int = -1,
    joint_on_parent: ArrayLike = (0.0, 0.0, 0.0),
    axis: ArrayLike = (1.0, 0.0, 0.0),
    direction: float = 1.0,
    coordinate: int = -1,
    principal: bool = False,
) -> Segment:
    """A ``divecore.Segment`` from parts given in a construction frame.

    The segment frame is the construction frame translated to the parts' centre of mass (axes
    unchanged), and the segment keeps the *full* symmetric inertia tensor about its centre of mass.
    ``joint`` is the joint to the parent in the construction frame (``joint_on_self`` becomes
    ``joint - centre``); ``joint_on_parent`` is that joint in the parent's *segment* frame (from
    the parent's centre of mass); ``joint=None`` (the default, meant for the trunk) sets
    ``joint_on_self`` to zero. With ``principal=True`` the construction axes must already be
    principal axes (off-diagonals below 1e-12 of the trace, else ValueError) and the diagonal is
    kept: the core has no fixed rotation between a segment frame and its joint, so rotating to
    principal axes is left to the caller's construction frame."""
    M, C, I = combine(parts)
    if principal:
        off = I - np.diag(np.diag(I))
        if np.max(np.abs(off)) > 1e-12 * np.trace(I):
            raise ValueError(f"segment_from_parts: segment {name!r}: the construction axes are not principal axes")
        I = np.diag(np.diag(I))
    j = np.zeros(3) if joint is None else np.asarray(joint, dtype=float) - C
    return Segment(
        name,
        M,
        I,
        parent=parent,
        joint_on_parent=np.asarray(joint_on_parent, dtype=float),
        joint_on_self=j,
        axis=np.asarray(axis, dtype=float),
        direction=float(direction),
        coordinate=coordinate,
    )


# ---------------------------------------------------------------------------------------------
# Frohlich's twelve parts (tab:dimensions)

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


# ---------------------------------------------------------------------------------------------
# body files

BODY_FORMAT = "divecore-body"
BODY_FORMAT_VERSION = 1

#: accepted units and their factor to SI; anything else is rejected with a ValueError
MASS_UNITS = {"kg": 1.0, "g": 1e-3}
LENGTH_UNITS = {"m": 1.0, "cm": 1e-2, "mm": 1e-3}
ANGLE_UNITS = {"rad": 1.0, "deg": math.pi / 180}
INERTIA_UNITS = {"kg m^2": 1.0, "kg cm^2": 1e-4, "g cm^2": 1e-7, "kg mm^2": 1e-6, "g mm^2": 1e-9}
_INERTIA_ALIASES = {"kg m2": "kg m^2", "kg*m^2": "kg m^2", "kg.m^2": "kg m^2", "kg·m²": "kg m^2", "kg m²": "kg m^2"}

_VEC3 = {"type": "array", "items": {"type": "number"}, "minItems": 3, "maxItems": 3}

#: JSON Schema (draft 2020-12) of a body file; ``validate_body_dict`` checks this and more
#: (unique names, parents listed before children, positive-definite inertias, triangle inequality).
BODY_SCHEMA: dict[str, Any] = {
    "$schema": "https://json-schema.org/draft/2020-12/schema",
    "$id": "https://divecore.invalid/schemas/body-1.json",
    "title": "divecore body model",
    "description": (
        "A tree of rigid segments. Segment 0 is the trunk (no parent); its frame is the body frame. "
        "Each segment's frame has its origin at the segment's centre of mass. A child's joint is at "
        "joint_on_parent (parent frame, from the parent's centre of mass) = joint_on_self (own "
        "frame, from its own centre of mass); its frame is rotated relative to the parent's by "
        "R_axis(direction * coordinate)."
    ),
    "type": "object",
    "required": ["units", "segments", "coordinates"],
    "properties": {
        "format": {"const": BODY_FORMAT},
        "version": {"const": BODY_FORMAT_VERSION},
        "name": {"type": "string"},
        "description": {"type": "string"},
        "units": {
            "type": "object",
            "required": ["mass", "length", "inertia"],
            "properties": {
                "mass": {"enum": sorted(MASS_UNITS)},
                "length": {"enum": sorted(LENGTH_UNITS)},
                "inertia": {"enum": sorted(INERTIA_UNITS) + sorted(_INERTIA_ALIASES)},
                "angle": {"enum": sorted(ANGLE_UNITS), "description": "of ranges; default rad"},
            },
            "additionalProperties": False,
        },
        "coordinates": {"type": "array", "items": {"type": "string", "minLength": 1}, "uniqueItems": True},
        "ranges": {
            "type": "object",
            "description": "[lower, upper] of a coordinate (units.angle); a coordinate not listed has [0, pi]",
            "additionalProperties": {"type": "array", "items": {"type": "number"}, "minItems": 2, "maxItems": 2},
        },
        "segments": {
            "type": "array",
            "minItems": 1,
            "items": {
                "type": "object",
                "required": ["name", "mass", "inertia"],
                "properties": {
                    "name": {"type": "string", "minLength": 1},
                    "mass": {"type": "number", "exclusiveMinimum": 0},
                    "inertia": {
                        "description": "about the centre of mass in the segment frame: principal "
                        "moments [Ixx, Iyy, Izz] or a symmetric 3x3 matrix",
                        "oneOf": [
                            _VEC3,
                            {"type": "array", "items": _VEC3, "minItems": 3, "maxItems": 3},
                        ],
                    },
                    "parent": {"type": ["string", "null"], "description": "name; null/absent for segment 0 only"},
                    "joint_on_parent": _VEC3,
                    "joint_on_self": _VEC3,
                    "axis": _VEC3,
                    "direction": {"enum": [1, -1]},
                    "coordinate": {"type": "string", "description": "a name from coordinates"},
                },
                "additionalProperties": False,
            },
        },
    },
    "additionalProperties": False,
}

_SEGMENT_KEYS = set(BODY_SCHEMA["properties"]["segments"]["items"]["properties"])
_TOP_KEYS = set(BODY_SCHEMA["properties"])


def _vec3(field: str, v: Any) -> np.ndarray:
    try:
        a = np.asarray(v, dtype=float)
    except (TypeError, ValueError):
        raise ValueError(f"{field}: must be 3 numbers, got {v!r}") from None
    if isinstance(v, (str, bytes)) or a.shape != (3,) or not np.all(np.isfinite(a)):
        raise ValueError(f"{field}: must be 3 finite numbers, got {v!r}")
    return a


def _number(field: str, v: Any) -> float:
    if isinstance(v, bool) or not isinstance(v, (int, float)) or not math.isfinite(v):
        raise ValueError(f"{field}: must be a finite number, got {v!r}")
    return float(v)


def _inertia(field: str, v: Any) -> np.ndarray:
    try:
        a = np.asarray(v, dtype=float)
    except (TypeError, ValueError):
        raise ValueError(f"{field}: must be 3 principal moments or a 3x3 matrix, got {v!r}") from None
    if a.shape == (3,):
        a = np.diag(a)
    if a.shape != (3, 3) or not np.all(np.isfinite(a)):
        raise ValueError(f"{field}: must be 3 principal moments or a 3x3 matrix of finite numbers, got {v!r}")
    scale = max(float(np.max(np.abs(a))), 1e-300)
    if np.max(np.abs(a - a.T)) > 1e-12 * scale:
        raise ValueError(f"{field}: the 3x3 inertia must be symmetric")
    w = np.linalg.eigvalsh(0.5 * (a + a.T))
    if not w[0] > 0:
        raise ValueError(f"{field}: not positive definite (principal moments {w.tolist()})")
    if w[2] > w[0] + w[1] * (1 + 1e-12):
        raise ValueError(
            f"{field}: principal moments {w.tolist()} violate the triangle inequality "
            "(the largest exceeds the sum of the other two): no mass distribution has them"
        )
    return a


def _ranges(ranges: Any, coords: list[str], factor: float) -> dict[str, list[float]]:
    if not isinstance(ranges, Mapping):
        raise ValueError(f"ranges: must be a mapping of coordinate name to [lower, upper], got {ranges!r}")
    out = {}
    for name, r in ranges.items():
        if name not in coords:
            raise ValueError(f"ranges: unknown coordinate {name!r}; known: {list(coords)}")
        field = f"ranges.{name}"
        if not isinstance(r, (list, tuple)) or len(r) != 2:
            raise ValueError(f"{field}: must be [lower, upper], got {r!r}")
        lower, upper = (_number(field, v) * factor for v in r)
        if not lower < upper:
            raise ValueError(f"{field}: lower = {r[0]!r} must be below upper = {r[1]!r}")
        out[name] = [lower, upper]
    return out


def _unit(field: str, table: Mapping[str, float], value: Any, aliases: Mapping[str, str] | None = None) -> float:
    if not isinstance(value, str):
        raise ValueError(f"{field}: must be a string unit, one of {sorted(table)}, got {value!r}")
    key = " ".join(value.strip().split())
    if aliases:
        key = aliases.get(key, key)
    if key not in table:
        raise ValueError(f"{field}: unknown unit {value!r}; use one of {sorted(table)}")
    return table[key]


def validate_body_dict(d: Any) -> dict[str, Any]:
    """Check a body dict (as read from a file) and return it normalised to SI units: every segment
    with all keys, inertia as a 3x3 list, parent None for segment 0. Raises ValueError naming the
    field (e.g. ``segments[1] ('left_arm').inertia``) for a missing field, an unknown key, an
    unknown unit, a non-positive mass, an inertia that is not symmetric / positive definite / within
    the triangle inequality, a duplicate name, an unknown or later-listed parent, an unknown
    coordinate, a direction other than +-1, or a coordinate that drives no joint.

    Units: mass kg or g, length m, cm or mm, inertia kg m^2, kg cm^2, g cm^2, kg mm^2, g mm^2
    are converted to SI; any other unit is rejected."""
    if not isinstance(d, Mapping):
        raise ValueError(f"body: must be a mapping (JSON object), got {type(d).__name__}")
    for key in ("units", "segments", "coordinates"):
        if key not in d:
            raise ValueError(f"body: missing required field {key!r}")
    extra = set(d) - _TOP_KEYS
    if extra:
        raise ValueError(f"body: unknown field(s) {sorted(extra)}; allowed: {sorted(_TOP_KEYS)}")
    if "format" in d and d["format"] != BODY_FORMAT:
        raise ValueError(f"format: must be {BODY_FORMAT!r}, got {d['format']!r}")
    if "version" in d and d["version"] != BODY_FORMAT_VERSION:
        raise ValueError(f"version: only version {BODY_FORMAT_VERSION} is supported, got {d['version']!r}")
    units = d["units"]
    if not isinstance(units, Mapping):
        raise ValueError("units: must be a mapping with mass, length and inertia")
    for key in ("mass", "length", "inertia"):
        if key not in units:
            raise ValueError(f"units: missing required field 'units.{key}'")
    extra = set(units) - {"mass", "length", "inertia", "angle"}
    if extra:
        raise ValueError(f"units: unknown field(s) {sorted(extra)}")
    fa = _unit("units.angle", ANGLE_UNITS, units.get("angle", "rad"))
    fm = _unit("units.mass", MASS_UNITS, units["mass"])
    fl = _unit("units.length", LENGTH_UNITS, units["length"])
    fi = _unit("units.inertia", INERTIA_UNITS, units["inertia"], _INERTIA_ALIASES)

    coords = d["coordinates"]
    if not isinstance(coords, (list, tuple)) or not all(isinstance(c, str) and c for c in coords):
        raise ValueError(f"coordinates: must be a list of non-empty names, got {coords!r}")
    if len(set(coords)) != len(coords):
        raise ValueError(f"coordinates: duplicate names in {list(coords)!r}")
    segs = d["segments"]
    if not isinstance(segs, (list, tuple)) or not segs:
        raise ValueError("segments: must be a non-empty list")
    names: list[str] = []
    out_segs = []
    used: set[str] = set()
    for k, s in enumerate(segs):
        where = f"segments[{k}]"
        if not isinstance(s, Mapping):
            raise ValueError(f"{where}: must be a mapping")
        if "name" not in s:
            raise ValueError(f"{where}: missing required field 'name'")
        name = s["name"]
        if not isinstance(name, str) or not name:
            raise ValueError(f"{where}.name: must be a non-empty string, got {name!r}")
        where = f"segments[{k}] ({name!r})"
        if name in names:
            raise ValueError(f"{where}.name: duplicate segment name")
        extra = set(s) - _SEGMENT_KEYS
        if extra:
            raise ValueError(f"{where}: unknown field(s) {sorted(extra)}; allowed: {sorted(_SEGMENT_KEYS)}")
        for key in ("mass", "inertia"):
            if key not in s:
                raise ValueError(f"{where}: missing required field {key!r}")
        mass = _number(f"{where}.mass", s["mass"]) * fm
        if not mass > 0:
            raise ValueError(f"{where}.mass: must be positive, got {s['mass']!r}")
        inertia = _inertia(f"{where}.inertia", s["inertia"]) * fi
        parent = s.get("parent")
        seg: dict[str, Any] = {"name": name, "mass": mass, "inertia": inertia.tolist()}
        if k == 0:
            if parent is not None:
                raise ValueError(f"{where}.parent: segment 0 is the trunk and has no parent, got {parent!r}")
            for key in ("joint_on_parent", "joint_on_self", "axis", "direction", "coordinate"):
                if key in s:
                    raise ValueError(f"{where}.{key}: segment 0 has no joint")
            seg.update(parent=None, joint_on_parent=[0.0] * 3, joint_on_self=[0.0] * 3, axis=[1.0, 0.0, 0.0],
                       direction=1, coordinate=None)
        else:
            if parent is None:
                raise ValueError(f"{where}: missing required field 'parent' (only segment 0 has none)")
            if not isinstance(parent, str):
                raise ValueError(f"{where}.parent: must be a segment name, got {parent!r}")
            if parent not in names:
                if any(isinstance(t, Mapping) and t.get("name") == parent for t in segs):
                    raise ValueError(f"{where}.parent: {parent!r} must be listed before {name!r}")
                raise ValueError(f"{where}.parent: unknown segment {parent!r}; known: {names}")
            for key in ("joint_on_parent", "joint_on_self", "axis", "coordinate"):
                if key not in s:
                    raise ValueError(f"{where}: missing required field {key!r}")
            axis = _vec3(f"{where}.axis", s["axis"])
            if not np.linalg.norm(axis) > 0:
                raise ValueError(f"{where}.axis: must be non-zero")
            direction = s.get("direction", 1)
            if isinstance(direction, bool) or direction not in (1, -1):
                raise ValueError(f"{where}.direction: must be 1 or -1, got {direction!r}")
            coord = s["coordinate"]
            if coord not in coords:
                raise ValueError(f"{where}.coordinate: unknown coordinate {coord!r}; known: {list(coords)}")
            used.add(coord)
            seg.update(
                parent=parent,
                joint_on_parent=(_vec3(f"{where}.joint_on_parent", s["joint_on_parent"]) * fl).tolist(),
                joint_on_self=(_vec3(f"{where}.joint_on_self", s["joint_on_self"]) * fl).tolist(),
                axis=axis.tolist(),
                direction=int(direction),
                coordinate=coord,
            )
        names.append(name)
        out_segs.append(seg)
    unused = [c for c in coords if c not in used]
    if unused:
        raise ValueError(f"coordinates: {unused} drive(s) no joint")
    out = {"format": BODY_FORMAT, "version": BODY_FORMAT_VERSION,
           "units": {"mass": "kg", "length": "m", "inertia": "kg m^2"},
           "coordinates": list(coords), "segments": out_segs}
    if "ranges" in d:
        out["ranges"] = _ranges(d["ranges"], coords, fa)
    for key in ("name", "description"):
        if key in d:
            if not isinstance(d[key], str):
                raise ValueError(f"{key}: must be a string")
            out[key] = d[key]
    return out


def body_from_dict(d: Mapping[str, Any]) -> Body:
    """A Body from a dict in the body-file format (see ``BODY_SCHEMA``), validated first::

        {"format": "divecore-body", "version": 1,
         "units": {"mass": "kg", "length": "m", "inertia": "kg m^2"},
         "coordinates": ["alpha_l", "alpha_r"],
         "segments": [
           {"name": "trunk", "mass": 66.319, "inertia": [14.204, 13.867, 0.612]},
           {"name": "left_arm", "mass": 4.66, "inertia": [0.176, 0.176, 0.005], "parent": "trunk",
            "joint_on_parent": [0, 0.2, 0.5196], "joint_on_self": [0, 0, 0.3647],
            "axis": [1, 0, 0], "direction": 1, "coordinate": "alpha_l"}, ...]}

    ``inertia`` is about the segment's centre of mass in its own frame: 3 principal moments or a
    symmetric 3x3 matrix."""
    n = validate_body_dict(d)
    names = [s["name"] for s in n["segments"]]
    coords = n["coordinates"]
    segs = []
    for s in n["segments"]:
        segs.append(
            Segment(
                s["name"],
                s["mass"],
                np.asarray(s["inertia"], dtype=float),
                parent=-1 if s["parent"] is None else names.index(s["parent"]),
                joint_on_parent=np.asarray(s["joint_on_parent"], dtype=float),
                joint_on_self=np.asarray(s["joint_on_self"], dtype=float),
                axis=np.asarray(s["axis"], dtype=float),
                direction=float(s["direction"]),
                coordinate=-1 if s["coordinate"] is None else coords.index(s["coordinate"]),
            )
        )
    default = (0.0, math.pi)
    ranges = [tuple(n.get("ranges", {}).get(c, default)) for c in coords]
    try:
        return Body(segs, list(coords), ranges)
    except ValueError as e:  # the core's own checks, e.g. a joint it cannot build
        raise ValueError(f"body: {e}") from None


def body_to_dict(body: Body, *, name: str | None = None) -> dict[str, Any]:
    """The body-file dict of a Body (SI units; diagonal inertias written as 3 moments, others as
    3x3). Floats are kept exactly: JSON round trips are bit-exact."""
    if not isinstance(body, Body):
        raise TypeError(f"body must be a divecore.Body, got {type(body).__name__}")
    if name is not None:
        _checks.text("name", name)
    segs = body.segments
    coords = list(body.coordinates)
    out_segs = []
    for s in segs:
        I = np.asarray(s.inertia, dtype=float)
        off = I - np.diag(np.diag(I))
        inertia = [float(x) for x in np.diag(I)] if not np.any(off) else [[float(x) for x in row] for row in I]
        e: dict[str, Any] = {"name": s.name, "mass": float(s.mass), "inertia": inertia}
        if s.parent >= 0:
            e.update(
                parent=segs[s.parent].name,
                joint_on_parent=[float(x) for x in s.joint_on_parent],
                joint_on_self=[float(x) for x in s.joint_on_self],
                axis=[float(x) for x in s.axis],
                direction=int(s.direction),
                coordinate=coords[s.coordinate],
            )
        out_segs.append(e)
    d: dict[str, Any] = {"format": BODY_FORMAT, "version": BODY_FORMAT_VERSION}
    if name is not None:
        d["name"] = name
    d.update(units={"mass": "kg", "length": "m", "inertia": "kg m^2"}, coordinates=coords, segments=out_segs)
    ranges = {c: [float(lo), float(hi)] for c, (lo, hi) in zip(coords, body.ranges) if (lo, hi) != (0.0, math.pi)}
    if ranges:
        d["ranges"] = ranges
    return d


def save_body(body: Body, path: str | os.PathLike, *, name: str | None = None) -> None:
    """Write a body file (JSON only; TOML is read-only here)."""
    p = os.fspath(path)
    if not p.lower().endswith(".json"):
        raise ValueError(f"path: body files are written as .json (TOML is read-only), got {p!r}")
    data = body_to_dict(body, name=name)  # checked before the file is touched
    with open(p, "w", encoding="utf-8") as f:
        json.dump(data, f, indent=2)
        f.write("\n")


def load_body(path: str | os.PathLike) -> Body:
    """Read a body file: .json, or .toml when ``tomllib`` is available (Python >= 3.11). In TOML the
    trunk's ``parent`` is omitted (TOML has no null) and segments are ``[[segments]]`` tables."""
    p = os.fspath(path)
    low = p.lower()
    if low.endswith(".json"):
        with open(p, encoding="utf-8") as f:
            try:
                d = json.load(f)
            except json.JSONDecodeError as e:
                raise ValueError(f"{p}: not valid JSON: {e}") from None
    elif low.endswith(".toml"):
        try:
            import tomllib
        except ImportError:  # pragma: no cover - Python < 3.11
            raise ValueError(f"{p}: TOML body files need Python >= 3.11 (tomllib); use JSON") from None
        with open(p, "rb") as f:
            try:
                d = tomllib.load(f)
            except tomllib.TOMLDecodeError as e:
                raise ValueError(f"{p}: not valid TOML: {e}") from None
    else:
        raise ValueError(f"path: a body file must end in .json or .toml, got {p!r}")
    try:
        return body_from_dict(d)
    except ValueError as e:
        raise ValueError(f"{p}: {e}") from None


#: body names accepted by ``resolve_body``
NAMED_BODIES = {"frohlich": Body.frohlich, "frohlich-parts": frohlich_from_parts}


def resolve_body(spec: Any = None) -> Body:
    """The Body meant by ``spec``: None or "frohlich" (the paper's Appendix A model, the default),
    "frohlich-parts" (``frohlich_from_parts()``), "yeadon:PATH" (an athlete's measurements, yeadon's
    format, through divecore.yeadon_body), a Body (returned as is), a dict in the body-file format,
    or a path (str or os.PathLike) to a .json / .toml body file."""
    if spec is None:
        return Body.frohlich()
    if isinstance(spec, Body):
        return spec
    if isinstance(spec, Mapping):
        return body_from_dict(spec)
    if isinstance(spec, (str, os.PathLike)):
        s = os.fspath(spec)
        if isinstance(spec, str) and s.strip().lower() in NAMED_BODIES:
            return NAMED_BODIES[s.strip().lower()]()
        if isinstance(spec, str) and s.strip().lower().startswith("yeadon:"):
            from .yeadon_body import resolve

            return resolve(s.strip())
        if os.path.isfile(s):
            return load_body(s)
        raise ValueError(
            f"body: {s!r} is neither a body name ({', '.join(sorted(NAMED_BODIES))}), yeadon:PATH, nor an existing "
            f".json/.toml file"
        )
    raise TypeError(f"body: expected None, a name, a path, a dict or a divecore.Body, got {type(spec).__name__}")
