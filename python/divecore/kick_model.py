"""The kick model: dives built from impulsive shape changes (sec:fastkick, sec:som2twi).

Every number is computed from the body model (`Body`, default `Body.frohlich()`) and the exact rigid
solution (`RigidOrbit`, eq:Lorbit); nothing of the paper's printed output is used. The paper computed
with unrounded segment data, so its printed values differ from ours by about 0.1 % (NOTES.md).

Conventions (README, NOTES.md): shapes UU = (pi, pi), DU = (0, pi), UD = (pi, 0); a kick named by its
arm code applies L+ = R_x(Theta) L- (eq:Lkick) with Theta = `body.tilt(code)`; X = -tilt("LU"),
Y = tilt("HL"); p is the principal angle of DU (eq:p), R_p = R_x(p); l = (0, l, 0) is the pure
somersault and l_t = (0, 0, -l) the pure twist. Times scale as 1/l and energies as l^2, so the
coefficients of the timing formulas (times x l) do not depend on l.

Public functions

* `five_stage(m, n)`, `five_stage_coefficients()`, `five_stage_sequence(m, n)`: tab:5stage.
* `nine_stage(m, n)`, `nine_stage_coefficients()`, `nine_stage_sequence(m, n)`: tab:9stage.
* `max_twists(m, mechanism)`: the largest whole number of twists with every stage time positive.
* `kick_timing_curve(tau3, kick)`, `kick_timing_maximum(kick)`, `wobbling_threshold(kick)`: fig:E5tk.
* `som2twi()`, `som2twi_sequence()`: tab:som2twi and fig:twistorbit.
"""

from __future__ import annotations

import math
import numbers
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from . import _core
from ._core import Body, RigidOrbit, Stage
from .tables import Column, Table

__all__ = [
    "five_stage",
    "five_stage_coefficients",
    "five_stage_sequence",
    "kick_timing_curve",
    "kick_timing_maximum",
    "max_twists",
    "nine_stage",
    "nine_stage_coefficients",
    "nine_stage_sequence",
    "som2twi",
    "som2twi_sequence",
    "wobbling_threshold",
]

PI = math.pi
SHAPES = {"UU": (PI, PI), "DU": (0.0, PI), "UD": (PI, 0.0)}
MECHANISMS = ("five-stage", "nine-stage")
# The shape a fig:E5tk kick ends in: HU brings DU to UU, HL brings DU to UD.
TIMING_KICKS = {"HU": "UU", "HL": "UD"}


# --------------------------------------------------------------------------------------------------
# Input validation: ValueError naming the argument and its valid range.


def _real(value, name: str) -> float:
    if isinstance(value, bool) or not isinstance(value, numbers.Real):
        raise ValueError(f"{name} = {value!r} must be a real number")
    return float(value)


def _check_l(l) -> float:
    l = _real(l, "l")
    if not math.isfinite(l) or l <= 0:
        raise ValueError(f"l = {l} is outside (0, inf): the angular momentum must be positive and finite")
    return l


def _check_m(m) -> float:
    m = _real(m, "somersaults")
    if not math.isfinite(m) or m <= 0:
        raise ValueError(f"somersaults = {m} is outside (0, inf)")
    return m


def _check_n(n) -> int:
    if isinstance(n, bool) or not isinstance(n, numbers.Real) or not math.isfinite(float(n)):
        raise ValueError(f"twists = {n!r} must be a whole number >= 1")
    if float(n) != math.floor(float(n)):
        raise ValueError(
            f"twists = {n!r} must be a whole number >= 1: a dive that starts and ends in pure "
            "somersault (0, l, 0) makes whole twists"
        )
    n = int(n)
    if n < 1:
        raise ValueError(f"twists = {n} is outside [1, inf): a twisting dive makes at least one twist")
    return n


def _check_body(body) -> Body:
    """None or 'frohlich' (the default model), a file, a dict or a Body (divecore.body.resolve_body)."""
    from .body import resolve_body

    return resolve_body(body)


def _check_mechanism(mechanism) -> str:
    if mechanism not in MECHANISMS:
        raise ValueError(f"mechanism = {mechanism!r} is not one of {', '.join(MECHANISMS)}")
    return mechanism


def _check_kick(kick) -> str:
    if kick not in TIMING_KICKS:
        raise ValueError(f"kick = {kick!r} is not one of HU (fig:E5tk, the 5-stage family) or HL (the 9-stage kick)")
    return kick


# --------------------------------------------------------------------------------------------------
# Root finding: scipy's brentq when scipy is there (a test extra), our own bisection otherwise.


def _bisect(f: Callable[[float], float], a: float, b: float, fa: float, xtol: float) -> float:
    for _ in range(200):
        c = 0.5 * (a + b)
        if b - a <= xtol or c in (a, b):
            return c
        fc = f(c)
        if fc == 0:
            return c
        if (fc < 0) == (fa < 0):
            a, fa = c, fc
        else:
            b = c
    return 0.5 * (a + b)


def _root(f: Callable[[float], float], a: float, b: float) -> float:
    """A root of f in [a, b], where f(a) and f(b) differ in sign."""
    fa, fb = f(a), f(b)
    if fa == 0:
        return a
    if fb == 0:
        return b
    if (fa < 0) == (fb < 0):
        raise ValueError(f"no sign change of the bracket [{a}, {b}]")
    xtol = 4 * np.finfo(float).eps * max(abs(a), abs(b), 1e-300)
    try:
        from scipy.optimize import brentq
    except ImportError:  # scipy is a test extra; numpy is the only runtime dependency
        return _bisect(f, a, b, fa, xtol)
    return float(brentq(f, a, b, xtol=xtol, rtol=4 * np.finfo(float).eps, maxiter=200))


def _brackets(values: np.ndarray) -> np.ndarray:
    """Indices k with a sign change between values[k] and values[k + 1]."""
    s = np.sign(values)
    return np.nonzero(s[:-1] * s[1:] <= 0)[0]


# --------------------------------------------------------------------------------------------------
# The model: body, shapes, inertias, tilts and the orbits every construction starts from.


@dataclass(frozen=True)
class _Model:
    body: Body
    l: float
    I: dict  # shape code -> (3, 3) tensor of inertia
    X: float
    Y: float
    p: float  # eq:p of DU; UD has -p
    Isy: float
    Isz: float

    @staticmethod
    def make(body, l) -> _Model:
        body = _check_body(body)
        l = _check_l(l)
        I = {code: np.asarray(body.inertia(*shape), dtype=float) for code, shape in SHAPES.items()}
        p, _ = body.principal(*SHAPES["DU"])
        _, Js = body.principal(*SHAPES["UU"])
        return _Model(body, l, I, -body.tilt("LU"), body.tilt("HL"), float(p), float(Js[1]), float(Js[2]))

    @property
    def ly(self) -> np.ndarray:
        return np.array([0.0, self.l, 0.0])

    def energy(self, shape: str, L) -> float:
        return float(_core.energy(self.I[shape], np.asarray(L, dtype=float)))

    def orbit3(self) -> RigidOrbit:
        """Stage 3 of every kick dive: DU through L_3(0) = R_x(-X) l (eq:L30)."""
        return RigidOrbit(self.I["DU"], _core.rotation_x(-self.X) @ self.ly)


def _phase(orbit: RigidOrbit) -> float:
    """Montgomery's somersault per twist period, 2 E T / l - S (eq:mont without the mod 2 pi)."""
    return 2 * orbit.energy * orbit.period / orbit.momentum - orbit.solid_angle


def _orbit_text(model: _Model, shape: str, orbit: RigidOrbit, index: int | str) -> str:
    """The paper's notation for an orbit: R_p L(t; E_i, J_t, c) with c as a fraction of T_i if it is one."""
    p_shape, _ = model.body.principal(*SHAPES[shape])
    if abs(p_shape) < 1e-12:
        rot = ""
    elif abs(p_shape - model.p) < 1e-12:
        rot = "R_p "
    elif abs(p_shape + model.p) < 1e-12:
        rot = "R_p^-1 "
    else:
        rot = f"R_x({p_shape:.5f}) "
    inertia = "I_s" if shape == "UU" else "J_t"
    c = orbit.phase_shift % orbit.period
    quarter = 4 * c / orbit.period
    if abs(quarter - round(quarter)) < 1e-9 and round(quarter) % 4:
        k = int(round(quarter)) % 4
        cs = {1: f"T_{index}/4", 2: f"T_{index}/2", 3: f"3T_{index}/4"}[k]
    elif abs(quarter - round(quarter)) < 1e-9:
        cs = "0"
    else:
        cs = f"{c * model.l:.4f}/l"
    return f"{rot}L(t; E_{index}, {inertia}, {cs})"


class _Vector(tuple):
    """L_i(0) in kg m^2/s: a tuple of floats (full precision in JSON) that prints short."""

    def __new__(cls, v):
        return super().__new__(cls, (float(x) + 0.0 for x in np.asarray(v, dtype=float)))

    def __str__(self) -> str:
        return "(" + ", ".join(format(x, ".6g") for x in self) + ")"


def _scaled_text(v, l: float) -> str:
    return "(" + ", ".join(format(x / l, ".3f") for x in v) + ") l"


_TIMING_COLUMNS = [
    Column("stage", "Stage", "", "d"),
    Column("shape", "Shape"),
    Column("energy", "E_i", "kg m^2/s^2", ".6g"),
    Column("period", "T_i", "s", ".6g"),
    Column("somersault_rate", "Somersault rate", "rad/s", ".6g"),
    Column("twist_rate", "Twist rate", "rad/s", ".6g"),
    Column("time", "tau_i", "s", ".6g"),
    Column("somersaults", "m_i", "", ".6g"),
    Column("twists", "n_i", "", ".6g"),
    Column("initial_text", "L_i(0)"),
    Column("initial", "L_i(0)", "kg m^2/s"),
    Column("orbit", "Orbit L_i(t)"),
]


def _rest_row(model: _Model, stage: int, tau: float) -> dict:
    """A stage in pure somersault: UU at the equilibrium l = (0, l, 0)."""
    E = model.energy("UU", model.ly)
    rate = 2 * E / model.l  # = l / I_s,y
    return dict(
        stage=stage,
        shape="UU",
        energy=E,
        period=math.inf,
        somersault_rate=rate,
        twist_rate=0.0,
        time=tau,
        somersaults=rate * tau / (2 * PI),
        twists=0.0,
        initial_text="(0, l, 0)",
        initial=_Vector(model.ly),
        orbit="(0, l, 0) at rest",
    )


def _twist_row(model: _Model, stage: int, shape: str, orbit: RigidOrbit, tau: float, text: str, L0) -> dict:
    T = orbit.period
    return dict(
        stage=stage,
        shape=shape,
        energy=orbit.energy,
        period=T,
        somersault_rate=_phase(orbit) / T,
        twist_rate=2 * PI / T,
        time=tau,
        somersaults=_phase(orbit) / T * tau / (2 * PI),
        twists=tau / T,
        initial_text=text,
        initial=_Vector(L0),
        orbit=_orbit_text(model, shape, orbit, stage),
    )


def _infeasible(mechanism: str, m: float, n: int, tau1: float, coeffs: dict) -> ValueError:
    stages = "5-stage" if mechanism == "five-stage" else "9-stage"
    x = (coeffs["tau1_m"] * m - coeffs.get("tau1_0", 0.0)) / coeffs["tau1_n"]
    nmax = math.ceil(x) - 1
    if nmax >= 1:
        return ValueError(
            f"{nmax} twists is the most this {stages} dive allows with {m:g} somersaults: with {n} the time "
            f"in pure somersault would be negative (tau_1 = {tau1:.2g} s)"
        )
    return ValueError(
        f"{m:g} somersaults are too few for any twist in the {stages} dive: the twisting alone already "
        f"turns more than {m:g} somersaults, so with {n} twist{'s' if n != 1 else ''} the time in pure "
        f"somersault would be negative (tau_1 = {tau1:.2g} s)"
    )


# --------------------------------------------------------------------------------------------------
# tab:5stage


def five_stage_coefficients(body: Body | None = None) -> dict:
    """The time coefficients of tab:5stage (times x l, independent of l).

    tau_1 = tau_5 = (tau1_m m - tau1_n n) / l and total time T_5 = (total_m m - total_n n) / l, from the
    somersault condition 2 pi m = 2 E_1 (tau_1 + tau_5) / l + n (2 E_3 T_3 / l - S_3) (eq:mont summed
    over the stages; the kicks add no phase since L_x = 0 at both). Paper: 64.7452, 19.4154,
    129.4905, 4.8699. Also T_3 (x l) and phase_3 = 2 E_3 T_3 / l - S_3 (somersault per twist, rad).
    """
    model = _Model.make(body, 100.0)
    o3 = model.orbit3()
    phi3 = _phase(o3)
    T3 = o3.period * model.l
    Isy = 1.0 / (2 * model.energy("UU", model.ly) / model.l**2)  # l^2 / (2 E_1)
    return dict(
        tau1_m=PI * Isy,
        tau1_n=Isy * phi3 / 2,
        total_m=2 * PI * Isy,
        total_n=Isy * phi3 - T3,
        T3=T3,
        phase_3=phi3,
    )


def five_stage_sequence(somersaults: float = 1.5, twists: int = 5, l: float = 100.0, body: Body | None = None) -> list:
    """The stages of tab:5stage for `divecore.run`: UU tau_1, LU kick, DU n T_3, HU kick, UU tau_5."""
    table = five_stage(somersaults, twists, l, body)
    t1, t3, t5 = table.column("time")
    return [Stage.rest("UU", t1), Stage.kick("LU"), Stage.rest("DU", t3), Stage.kick("HU"), Stage.rest("UU", t5)]


def five_stage(somersaults: float = 1.5, twists: int = 5, l: float = 100.0, body: Body | None = None) -> Table:
    """tab:5stage: the simple twisting somersault of m somersaults and n twists (fig:5stage).

    Stages 1, 3, 5 (UU, DU, UU) with LU and HU kicks between. Stage 1 and 5 rest at l = (0, l, 0)
    (E_1 = l^2 / (2 I_s,y), period inf, somersault rate l / I_s,y, no twist); stage 3 is the orbit
    through L_3(0) = R_x(-X) l (eq:L30, eq:L3orbit) for n whole periods T_3, with somersault rate
    (2 E_3 T_3 / l - S_3) / T_3 and twist rate 2 pi / T_3; tau_1 = tau_5 from the somersault condition.
    Raises ValueError when the dive is impossible (tau_1 <= 0), in words.
    """
    m, n = _check_m(somersaults), _check_n(twists)
    model = _Model.make(body, l)
    coeffs = five_stage_coefficients(model.body)
    tau1 = (coeffs["tau1_m"] * m - coeffs["tau1_n"] * n) / model.l
    if not tau1 > 0:
        raise _infeasible("five-stage", m, n, tau1, coeffs)
    o3 = model.orbit3()
    rows = [
        _rest_row(model, 1, tau1),
        _twist_row(model, 3, "DU", o3, n * o3.period, "R_x(-X) l", o3(0.0)),
        _rest_row(model, 5, tau1),
    ]
    total = sum(r["time"] for r in rows)
    return Table(
        title=f"tab:5stage  {m:g} somersaults, {n} twists, l = {model.l:g} kg m^2/s",
        columns=_TIMING_COLUMNS,
        rows=rows,
        totals={"stage": "sum", "time": total, "somersaults": sum(r["somersaults"] for r in rows),
                "twists": sum(r["twists"] for r in rows)},
        meta=dict(
            l=model.l, m=m, n=n, total_time=total, kicks=["LU", "HU"], X=model.X, p=model.p,
            coefficients=coeffs,
            tau1_formula=f"({coeffs['tau1_m']:.4f} m - {coeffs['tau1_n']:.4f} n) / l",
            total_formula=f"({coeffs['total_m']:.4f} m - {coeffs['total_n']:.4f} n) / l",
        ),
        notes=[
            f"tau_1 = tau_5 = ({coeffs['tau1_m']:.4f} m - {coeffs['tau1_n']:.4f} n)/l; "
            f"total ({coeffs['total_m']:.4f} m - {coeffs['total_n']:.4f} n)/l "
            "(paper: 64.7452, 19.4154; 129.4905, 4.8699).",
        ],
    )


# --------------------------------------------------------------------------------------------------
# tab:9stage


def _nine_orbits(model: _Model):
    """Stages 3, 5, 7 of tab:9stage: o3 (DU from R_x(-X) l), o5 (UD from the HL kick at T_3/2) and o7
    (DU from the LH kick after whole periods of o5, i.e. from L_3(T_3/2))."""
    o3 = model.orbit3()
    L3half = o3(o3.period / 2)
    o5 = RigidOrbit(model.I["UD"], _core.rotation_x(model.Y) @ L3half)
    o7 = RigidOrbit(model.I["DU"], L3half)
    return o3, o5, o7


def nine_stage_coefficients(body: Body | None = None) -> dict:
    """The time coefficients of tab:9stage (times x l, independent of l).

    tau_1 = tau_9 = (tau1_m m - tau1_n n - tau1_0) / l from Delta phi_kick = 2 pi m with
    Delta phi_kick = sum_i odd 2 E_i tau_i / l - S(E_3) - (n - 1) S(E_5) (tau_3 = tau_7 = T_3/2,
    tau_5 = (n - 1) T_5); total T_9 = (total_m m - total_n n - total_0) / l. Paper: 64.7452, 6.5082,
    12.9073; 129.4905, 1.6310, 3.2389. Also T_3, T_5 (x l) and the phases per twist phase_3, phase_5.
    """
    model = _Model.make(body, 100.0)
    o3, o5, _ = _nine_orbits(model)
    phi3, phi5 = _phase(o3), _phase(o5)
    T3, T5 = o3.period * model.l, o5.period * model.l
    Isy = 1.0 / (2 * model.energy("UU", model.ly) / model.l**2)
    return dict(
        tau1_m=PI * Isy,
        tau1_n=Isy * phi5 / 2,
        tau1_0=Isy * (phi3 - phi5) / 2,
        total_m=2 * PI * Isy,
        total_n=Isy * phi5 - T5,
        total_0=Isy * (phi3 - phi5) - T3 + T5,
        T3=T3,
        T5=T5,
        phase_3=phi3,
        phase_5=phi5,
    )


def nine_stage_sequence(somersaults: float = 1.5, twists: int = 5, l: float = 100.0, body: Body | None = None) -> list:
    """The stages of tab:9stage for `divecore.run`, with the LU, HL, LH and HU kicks between."""
    t1, t3, t5, t7, t9 = nine_stage(somersaults, twists, l, body).column("time")
    return [
        Stage.rest("UU", t1), Stage.kick("LU"), Stage.rest("DU", t3), Stage.kick("HL"), Stage.rest("UD", t5),
        Stage.kick("LH"), Stage.rest("DU", t7), Stage.kick("HU"), Stage.rest("UU", t9),
    ]


def nine_stage(somersaults: float = 1.5, twists: int = 5, l: float = 100.0, body: Body | None = None) -> Table:
    """tab:9stage: the faster twisting somersault of m somersaults and n twists (fig:9stage).

    Stages 1, 3, 5, 7, 9 (UU, DU, UD, DU, UU) with LU, HL, LH, HU kicks between: tau_3 = tau_7 = T_3/2
    (the HL kick at the maximum of fig:E5tk), stage 5 on the UD orbit through
    L_5(0) = R_x(Y) L_3(T_3/2) = -R_x(X + Y + 2p) l for tau_5 = (n - 1) T_5, stage 7 from
    L_7(0) = L_3(T_3/2) = -R_x(X + 2p) l back to R_x(-X) l, and tau_1 = tau_9 from Delta phi_kick = 2 pi m.
    n = 1 has tau_5 = 0 (the HL and LH kicks cancel) and is the 5-stage dive. Raises ValueError when
    the dive is impossible (tau_1 <= 0), in words.
    """
    m, n = _check_m(somersaults), _check_n(twists)
    model = _Model.make(body, l)
    coeffs = nine_stage_coefficients(model.body)
    tau1 = (coeffs["tau1_m"] * m - coeffs["tau1_n"] * n - coeffs["tau1_0"]) / model.l
    if not tau1 > 0:
        raise _infeasible("nine-stage", m, n, tau1, coeffs)
    o3, o5, o7 = _nine_orbits(model)
    rows = [
        _rest_row(model, 1, tau1),
        _twist_row(model, 3, "DU", o3, o3.period / 2, "R_x(-X) l", o3(0.0)),
        _twist_row(model, 5, "UD", o5, (n - 1) * o5.period, "-R_x(X+Y+2p) l", o5(0.0)),
        _twist_row(model, 7, "DU", o7, o3.period / 2, "-R_x(X+2p) l", o7(0.0)),  # T_7 = T_3
        _rest_row(model, 9, tau1),
    ]
    total = sum(r["time"] for r in rows)
    return Table(
        title=f"tab:9stage  {m:g} somersaults, {n} twists, l = {model.l:g} kg m^2/s",
        columns=_TIMING_COLUMNS,
        rows=rows,
        totals={"stage": "sum", "time": total, "somersaults": sum(r["somersaults"] for r in rows),
                "twists": sum(r["twists"] for r in rows)},
        meta=dict(
            l=model.l, m=m, n=n, total_time=total, kicks=["LU", "HL", "LH", "HU"], X=model.X, Y=model.Y,
            p=model.p, coefficients=coeffs,
            tau1_formula=f"({coeffs['tau1_m']:.4f} m - {coeffs['tau1_n']:.4f} n - {coeffs['tau1_0']:.4f}) / l",
            total_formula=f"({coeffs['total_m']:.4f} m - {coeffs['total_n']:.4f} n - {coeffs['total_0']:.4f}) / l",
        ),
        notes=[
            f"tau_1 = tau_9 = ({coeffs['tau1_m']:.4f} m - {coeffs['tau1_n']:.4f} n - {coeffs['tau1_0']:.4f})/l; "
            f"total ({coeffs['total_m']:.4f} m - {coeffs['total_n']:.4f} n - {coeffs['total_0']:.4f})/l "
            "(paper: 64.7452, 6.5082, 12.9073; 129.4905, 1.6310, 3.2389).",
        ],
    )


def max_twists(somersaults: float, mechanism: str = "five-stage", l: float = 100.0, body: Body | None = None) -> int:
    """The largest whole n for which every stage time of the dive is positive (sec:fastkick).

    tau_1 = (tau1_m m - tau1_n n - tau1_0) / l > 0 (tau1_0 = 0 for the 5-stage dive); the twisting
    stages' times grow with n. Paper, m = 1.5: 5 (five-stage) and 12 (nine-stage). The coefficients
    are times x l, so the answer does not depend on l (validated only). Raises ValueError when not
    even one twist fits.
    """
    m = _check_m(somersaults)
    mechanism = _check_mechanism(mechanism)
    _check_l(l)
    body = _check_body(body)
    coeffs = five_stage_coefficients(body) if mechanism == "five-stage" else nine_stage_coefficients(body)
    x = (coeffs["tau1_m"] * m - coeffs.get("tau1_0", 0.0)) / coeffs["tau1_n"]
    nmax = math.ceil(x) - 1  # strictly positive tau_1
    if nmax < 1:
        tau1 = (coeffs["tau1_m"] * m - coeffs["tau1_n"] - coeffs.get("tau1_0", 0.0)) / l
        raise _infeasible(mechanism, m, 1, tau1, coeffs)
    return int(nmax)


# --------------------------------------------------------------------------------------------------
# fig:E5tk


def kick_timing_curve(tau3, kick: str = "HU", l: float = 100.0, body: Body | None = None) -> np.ndarray:
    """fig:E5tk: E_5(tau_3), the energy after a kick performed tau_3 into stage 3.

    Stage 3 is the DU orbit through R_x(-X) l (eq:L30). kick = "HU": L_5(0; tau_3) = R_x(X) L_3(tau_3)
    in shape UU (the 5-stage family, the paper's figure); kick = "HL": R_x(Y) L_3(tau_3) in shape UD
    (the 9-stage kick). tau3 (s, >= 0) broadcasts; the result has its shape. E_5 is periodic in tau_3
    with period T_3; below `wobbling_threshold(kick)` the stage-5 motion is a wobbling somersault.
    """
    kick = _check_kick(kick)
    model = _Model.make(body, l)
    t = np.asarray(tau3, dtype=float)
    if not np.all(np.isfinite(t)) or np.any(t < 0):
        raise ValueError("tau3 must be finite and in [0, inf) (seconds spent in stage 3)")
    o3 = model.orbit3()
    L = np.asarray(o3(t), dtype=float)
    Lp = L @ _core.rotation_x(model.body.tilt(kick)).T
    Iinv = np.linalg.inv(model.I[TIMING_KICKS[kick]])
    E = 0.5 * np.einsum("...i,ij,...j->...", Lp, Iinv, Lp)
    return E if t.ndim else np.float64(E)


def _kick_timing_slope(model: _Model, kick: str, o3: RigidOrbit) -> Callable[[float], float]:
    """dE_5/dtau_3, exactly: dL_3/dt = L_3 x I_DU^-1 L_3 (eq:eom, A = 0), E_5 = L+^T I^-1 L+ / 2."""
    R = _core.rotation_x(model.body.tilt(kick))
    I3inv = np.linalg.inv(model.I["DU"])
    I5inv = np.linalg.inv(model.I[TIMING_KICKS[kick]])

    def slope(t: float) -> float:
        L = np.asarray(o3(t), dtype=float)
        dL = np.cross(L, I3inv @ L)
        return float((R @ L) @ I5inv @ (R @ dL))

    return slope


def kick_timing_maximum(kick: str = "HU", l: float = 100.0, body: Body | None = None) -> tuple:
    """The global maximum (tau_3, E_5) of fig:E5tk over one period T_3, found numerically.

    The curve is sampled densely over [0, T_3]; the best sample is refined to the zero of the exact
    slope dE_5/dtau_3 between its neighbours. Paper: E_5(T_3/2) = 0.0885 l^2 (HU) and 0.1835 l^2 (HL,
    tab:9stage E_5); the maximum sits at T_3/2 (compare it, do not assume it).
    """
    kick = _check_kick(kick)
    model = _Model.make(body, l)
    o3 = model.orbit3()
    T3 = o3.period
    t = np.linspace(0.0, T3, 2049)
    E = kick_timing_curve(t, kick, model.l, model.body)
    k = int(np.argmax(E[:-1]))  # periodic: the last sample is the first
    slope = _kick_timing_slope(model, kick, o3)
    a, b = t[k - 1] if k > 0 else -t[1], t[k + 1]
    if slope(a) > 0 > slope(b):
        tmax = _root(slope, a, b)
    else:  # the maximum is a sample itself (or flat): keep the sample
        tmax = float(t[k])
    tmax %= T3
    return float(tmax), float(kick_timing_curve(tmax, kick, model.l, model.body))


def wobbling_threshold(kick: str = "HU", l: float = 100.0, body: Body | None = None) -> float:
    """The separatrix energy l^2 / (2 J_y) of the shape a fig:E5tk kick ends in (fig:E5tk's shading).

    For HU (shape UU) it is l^2 / (2 I_s,y) = E_1; for HL (shape UD) l^2 / (2 J_t,y). E_5 below it is
    a wobbling somersault, above it a twisting somersault.
    """
    kick = _check_kick(kick)
    model = _Model.make(body, l)
    _, J = model.body.principal(*SHAPES[TIMING_KICKS[kick]])
    return model.l**2 / (2 * float(J[1]))


# --------------------------------------------------------------------------------------------------
# tab:som2twi, fig:twistorbit


def _som2twi_solution(model: _Model) -> dict:
    ly, lt = model.ly, np.array([0.0, 0.0, -model.l])
    Rx = _core.rotation_x
    o3 = model.orbit3()
    o5 = RigidOrbit(model.I["UD"], Rx(model.Y) @ o3(o3.period / 2))  # HL kick after half a twist
    o7 = RigidOrbit(model.I["DU"], Rx(-model.Y) @ o5(o5.period / 2))  # LH kick after half a twist
    LR = Rx(model.X) @ lt  # the UH kick from here gives the pure twist l_t
    oR = RigidOrbit(model.I["UD"], LR)
    axis = oR.principal_rotation[:, 2]
    side = np.sign(LR @ axis)  # which of the two closed curves of that energy L_R is on

    # tau_7: R_x(Y) L_7(tau_7) on the orbit L_R: same UD energy, same curve. Bracket on the dense exact
    # orbit, refine with a root finder.
    RY = Rx(model.Y)

    def gap(t: float) -> float:
        return model.energy("UD", RY @ o7(t)) - oR.energy

    t = np.linspace(0.0, o7.period, 2049)
    L9s = np.asarray(o7(t)) @ RY.T
    f = 0.5 * np.einsum("...i,ij,...j->...", L9s, np.linalg.inv(model.I["UD"]), L9s) - oR.energy
    roots = []
    for k in _brackets(f):
        if np.sign(L9s[k] @ axis) != side:
            continue
        r = _root(gap, float(t[k]), float(t[k + 1]))
        if not any(abs(r - q) < 1e-9 * o7.period for q in roots):
            roots.append(r)
    roots = [r for r in roots if r < o7.period * (1 - 1e-12)]
    if not roots:
        raise ValueError("no HL kick timing from stage 7 reaches the orbit L_R of this body (fig:twistorbit)")

    # tau_9: the time on L_R from L_9(0) to L_R, the zero of (L(t) x L_R) . axis with L(t) . L_R > 0.
    solutions = []
    for tau7 in roots:
        L9 = RY @ o7(tau7)
        o9 = RigidOrbit(model.I["UD"], L9)

        def cross(t: float, o9=o9) -> float:
            return float(np.cross(o9(t), LR) @ axis)

        ts = np.linspace(0.0, o9.period, 2049)
        P = np.asarray(o9(ts))
        h = np.cross(P, LR) @ axis
        # The plane through the axis and L_R cuts the orbit twice; L_R is the cut closest to it.
        cuts = [_root(cross, float(ts[k]), float(ts[k + 1])) for k in _brackets(h)]
        if not cuts:  # pragma: no cover - L_R is on o9 by construction
            raise ValueError("the orbit after the HL kick does not pass through L_R")
        tau9 = min(cuts, key=lambda c: float(np.linalg.norm(o9(c) - LR))) % o9.period
        solutions.append(dict(tau7=tau7, L9=L9, o9=o9, tau9=tau9))
    return dict(o3=o3, o5=o5, o7=o7, oR=oR, LR=LR, lt=lt, ly=ly, solutions=solutions)


def som2twi_sequence(l: float = 100.0, body: Body | None = None, root: int = 0,
                     tau1: float = 0.0, tau11: float = 0.0) -> list:
    """The kicks and rests of tab:som2twi for `divecore.run`, from l = (0, l, 0) to l_t = (0, 0, -l).

    root picks the tau_7 root (0: the earlier, the paper's); tau1 and tau11 are the (free) times in
    the pure somersault and in the pure twist.
    """
    model = _Model.make(body, l)
    sol = _som2twi_solution(model)
    if root not in range(len(sol["solutions"])):
        raise ValueError(f"root = {root!r} is outside 0..{len(sol['solutions']) - 1}")
    for name, v in (("tau1", tau1), ("tau11", tau11)):
        v = _real(v, name)
        if not math.isfinite(v) or v < 0:
            raise ValueError(f"{name} = {v} is outside [0, inf)")
    s = sol["solutions"][root]
    return [
        Stage.rest("UU", float(tau1)), Stage.kick("LU"), Stage.rest("DU", sol["o3"].period / 2), Stage.kick("HL"),
        Stage.rest("UD", sol["o5"].period / 2), Stage.kick("LH"), Stage.rest("DU", s["tau7"]), Stage.kick("HL"),
        Stage.rest("UD", s["tau9"]), Stage.kick("UH"), Stage.rest("UU", float(tau11)),
    ]


def som2twi(l: float = 100.0, body: Body | None = None) -> Table:
    """tab:som2twi: from pure somersault to pure twist by impulsive shape changes (sec:som2twi).

    Stage 1 UU at l; LU; stage 3 DU for T_3/2; HL; stage 5 UD from -R_x(X+Y+2p) l for T_5/2; LH;
    stage 7 DU from R_x(-X-2Y-4p) l for tau_7; HL; stage 9 UD on the orbit L_R through
    L_R = R_x(X) l_t for tau_9; UH; stage 11 the pure twist l_t = (0, 0, -l) in UU with
    E_t = l^2 / (2 I_s,z) (NOTES.md erratum: the paper's I_s,y should read I_s,z), T_t = 2 pi I_s,z / l.
    tau_7 solves "R_x(Y) L_7(tau_7) lies on L_R" (fig:twistorbit, two roots; the table uses the earlier,
    paper 3.4946/l), tau_9 is the time on L_R to the point L_R (paper 4.0735/l). meta holds both roots
    and their tau_9, L_R, E_t, T_t.
    """
    model = _Model.make(body, l)
    sol = _som2twi_solution(model)
    s = sol["solutions"][0]
    o3, o5, o7, o9 = sol["o3"], sol["o5"], sol["o7"], s["o9"]
    Et = model.energy("UU", sol["lt"])
    Tt = 2 * PI * model.Isz / model.l

    def row(stage, shape, orbit, tau, text, L0):
        r = _twist_row(model, stage, shape, orbit, tau, text, L0)
        return {k: r[k] for k in ("stage", "shape", "energy", "period", "time", "twist_rate", "twists",
                                  "initial_text", "initial", "orbit")}

    rest = _rest_row(model, 1, 0.0)
    rows = [
        {k: rest[k] for k in ("stage", "shape", "energy", "period", "time", "twist_rate", "initial_text",
                              "initial", "orbit")} | {"time": None, "twists": None, "initial_text": "l"},
        row(3, "DU", o3, o3.period / 2, "R_x(-X) l", o3(0.0)),
        row(5, "UD", o5, o5.period / 2, "-R_x(X+Y+2p) l", o5(0.0)),
        row(7, "DU", o7, s["tau7"], "R_x(-X-2Y-4p) l", o7(0.0)),
        row(9, "UD", o9, s["tau9"], _scaled_text(s["L9"], model.l), s["L9"]),
        dict(stage=11, shape="UU", energy=Et, period=Tt, time=None, twist_rate=2 * PI / Tt, twists=None,
             initial_text="l_t", initial=_Vector(sol["lt"]), orbit="(0, 0, -l) at rest"),
    ]
    columns = [c for c in _TIMING_COLUMNS if c.key not in ("somersault_rate", "somersaults")]
    roots = [x["tau7"] for x in sol["solutions"]]
    return Table(
        title=f"tab:som2twi  pure somersault to pure twist, l = {model.l:g} kg m^2/s",
        columns=columns,
        rows=rows,
        meta=dict(
            l=model.l,
            kicks=["LU", "HL", "LH", "HL", "UH"],
            tau7_roots=roots,
            tau9_roots=[x["tau9"] for x in sol["solutions"]],
            tau7=s["tau7"],
            tau9=s["tau9"],
            L_R=_Vector(sol["LR"]),
            E_R=sol["oR"].energy,
            E_t=Et,
            T_t=Tt,
            X=model.X,
            Y=model.Y,
            p=model.p,
        ),
        notes=[
            "tau_7 roots (x l): " + ", ".join(f"{r * model.l:.4f}" for r in roots)
            + f" (paper: earlier 3.4946); tau_9 = {s['tau9'] * model.l:.4f}/l (paper 4.0735/l).",
            "E_t = l^2 / (2 I_s,z) per the NOTES.md erratum (the paper prints I_s,y).",
        ],
    )
