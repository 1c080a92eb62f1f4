"""The paper's figures, drawn from divecore's own computation (issue #6).

One function per figure; each returns a `matplotlib.figure.Figure` built without pyplot (no global
state, no display: headless-safe) and works for any dive divecore can build (`somersaults`,
`twists`, `l`, `shape_time`, or a ready `dive=`). matplotlib is an optional dependency
(``pip install 'divecore[plot]'``) and is imported only when a figure is drawn.

* `FIGURES`: name -> function (the paper's \\label without ``fig:``).
* `render(name, path, **options)`: draw a figure and save it as .png, .pdf or .svg.

The data each figure shows are its first lines (``ax.lines``), in the order the docstrings give, so
that tests and users can read them back with ``get_xydata()`` (``get_data_3d()`` on 3-D axes).
"""

from __future__ import annotations

import functools
import math
import os
from collections.abc import Callable

import numpy as np

from . import _core
from ._core import Body, RigidOrbit
from ._plotting import FORMATS, SHAPES, _add_3d, _figure
from .body import resolve_body
from .body_figures import BODY_FIGURES

__all__ = [
    "FIGURES",
    "E5tk",
    "E5slow",
    "E7slow",
    "Lqfullcurve",
    "Lsphereall",
    "L3kick",
    "areas",
    "ninestagekick",
    "render",
    "rigidorbit",
    "som2twi",
    "sphereY",
    "twistorbit",
]

PI = math.pi
_MOMENTUM = r"kg m$^2$/s"
_ENERGY = "J"
_COLORS = ("C0", "C1", "C2", "C3")


# --------------------------------------------------------------------------------------------------
# The dive a figure shows


@functools.lru_cache(maxsize=16)
def _cached_dive(somersaults: float, twists: int, l: float, shape_time: float):  # noqa: E741
    from .dives import build_dive

    return build_dive(somersaults, twists, l=l, shape_time=shape_time)


def _dive(dive=None, somersaults=1.5, twists=5, l=100.0, shape_time=0.25, body=None):  # noqa: E741
    if dive is not None:
        return dive
    if body is not None:
        from .dives import build_dive

        return build_dive(somersaults, twists, l=l, shape_time=shape_time, body=body)
    return _cached_dive(float(somersaults), int(twists), float(l), float(shape_time))


def _body(body) -> Body:
    return resolve_body(body)


def _describe(dive) -> str:
    return (f"{dive.name + ': ' if getattr(dive, 'name', None) else ''}{dive.somersaults:g} somersaults, "
            f"{dive.twists} twists, l = {dive.l:g} {_MOMENTUM}, " + r"$\tau_{shape}$" + f" = {dive.shape_time:g} s")


def _boundaries(stages) -> np.ndarray:
    """Start times of every stage and the end time, s."""
    return np.concatenate([[0.0], np.cumsum([s.duration for s in stages])])


def _need_nine(dive, figure: str):
    if dive.mechanism != "nine-stage":
        raise ValueError(f"{figure} shows a stage of the 9-stage dive (fig:9stage); this dive is built with the "
                         f"{dive.mechanism} mechanism")


def _check_samples(samples, name="samples", low=3) -> int:
    if isinstance(samples, bool) or not isinstance(samples, (int, np.integer)) or samples < low:
        raise ValueError(f"{name} = {samples!r} is outside [{low}, inf) (a whole number)")
    return int(samples)


# --------------------------------------------------------------------------------------------------
# Geometry helpers


def mercator(L) -> tuple[np.ndarray, np.ndarray]:
    """(longitude, latitude) in rad of body-frame angular momenta L (..., 3): longitude atan2(L_y, L_x)
    unwrapped along the path (the mod 2 pi removed), latitude asin(L_z / |L|)."""
    L = np.asarray(L, dtype=float)
    lon = np.unwrap(np.arctan2(L[..., 1], L[..., 0]))
    lat = np.arcsin(np.clip(L[..., 2] / np.linalg.norm(L, axis=-1), -1.0, 1.0))
    return lon, lat


def _sphere(ax, l: float, title: str | None = None):  # noqa: E741
    """The L-sphere of radius l as a light wireframe with the axes (no Line2D: ax.lines stays data)."""
    u = np.linspace(0, 2 * PI, 37)
    v = np.linspace(0, PI, 19)
    x = l * np.outer(np.cos(u), np.sin(v))
    y = l * np.outer(np.sin(u), np.sin(v))
    z = l * np.outer(np.ones_like(u), np.cos(v))
    ax.plot_surface(x, y, z, color="0.85", alpha=0.25, linewidth=0, shade=False)
    ax.plot_wireframe(x, y, z, color="0.6", linewidth=0.3, rstride=2, cstride=2)
    ax.set_xlabel(r"$L_x$ (" + _MOMENTUM + ")")
    ax.set_ylabel(r"$L_y$ (" + _MOMENTUM + ")")
    ax.set_zlabel(r"$L_z$ (" + _MOMENTUM + ")")
    lim = 1.05 * l
    ax.set_xlim(-lim, lim)
    ax.set_ylim(-lim, lim)
    ax.set_zlim(-lim, lim)
    ax.set_box_aspect((1, 1, 1))
    if title:
        ax.set_title(title)


def _mercator_axes(ax, title: str | None = None):
    ax.set_xlabel(r"longitude atan2($L_y$, $L_x$) (rad)")
    ax.set_ylabel(r"latitude asin($L_z/l$) (rad)")
    ax.grid(True, linewidth=0.3)
    if title:
        ax.set_title(title)


def _shade_area(ax, lon, lat, color="C0", alpha=0.3):
    """Shade between the curve (lon, lat) and the equator: one polygon closed along the equator."""
    from matplotlib.patches import Polygon

    xy = np.concatenate([[[lon[0], 0.0]], np.stack([lon, lat], -1), [[lon[-1], 0.0]]])
    ax.add_patch(Polygon(xy, closed=True, facecolor=color, edgecolor="none", alpha=alpha))


def _orbit_points(I, L0, samples=400) -> tuple[np.ndarray, RigidOrbit]:
    orbit = RigidOrbit(np.asarray(I, dtype=float), np.asarray(L0, dtype=float))
    T = orbit.period
    if not math.isfinite(T):
        raise ValueError("the orbit through L0 is a separatrix or an equilibrium: no period to sample")
    return np.asarray(orbit(np.linspace(0.0, T, samples)), dtype=float), orbit


def _principal_separatrices(I, l: float, samples=401) -> list[np.ndarray]:  # noqa: E741
    """The four separatrix arcs of 2E = l^2 / J_y (eq:Lsol's limit): the sphere cuts the ellipsoid in
    the two great circles L_z = +-k L_x (principal frame), k^2 = (1/J_y - 1/J_x) / (1/J_z - 1/J_y),
    each cut by the poles (0, +-l, 0) into two arcs. Returned in the body frame."""
    I = np.asarray(I, dtype=float)  # noqa: E741
    w, V = np.linalg.eigh(I)
    order = np.argsort(w)[::-1]  # J_x > J_y > J_z
    J, V = w[order], V[:, order]
    if np.linalg.det(V) < 0:
        V[:, 2] = -V[:, 2]
    k = math.sqrt((1 / J[1] - 1 / J[0]) / (1 / J[2] - 1 / J[1]))
    arcs = []
    s = np.linspace(0.0, PI, samples)
    for sz in (1.0, -1.0):
        n = np.array([1.0, 0.0, sz * k]) / math.hypot(1.0, k)  # unit vector in the circle's plane
        for side in (1.0, -1.0):
            P = l * (np.outer(np.cos(s), [0.0, 1.0, 0.0]) + side * np.outer(np.sin(s), n))
            arcs.append(P @ V.T)
    return arcs


# --------------------------------------------------------------------------------------------------
# fig:E5tk


def E5tk(l: float = 100.0, kicks=("HU", "HL"), samples: int = 801, periods: float = 1.0,  # noqa: E741
         body: Body | None = None, **_ignored):
    """fig:E5tk: E_5 against tau_3 in the kick model (LU kick, DU rest for tau_3, then the `kicks`).

    Lines: [0] E_5(tau_3) for kicks[0] (HU, the paper's curve), [1] for kicks[1] (HL), ...; then the
    wobbling threshold l^2 / (2 J_y) of each kick's end shape (horizontal), then the maxima (markers).
    The region E_5 < l^2 / (2 I_s,y) (wobbling somersault after the HU kick) is shaded. The curve
    contains its exact maximum (`kick_model.kick_timing_maximum`).
    """
    from . import kick_model

    samples = _check_samples(samples)
    body = _body(body)
    if isinstance(kicks, str):
        kicks = (kicks,)
    X = -body.tilt("LU")
    o3 = RigidOrbit(body.inertia(*SHAPES["DU"]), _core.rotation_x(-X) @ np.array([0.0, l, 0.0]))
    T3 = o3.period
    fig = _figure(figsize=(7.0, 4.6), layout="constrained")
    ax = fig.add_subplot()
    maxima, thresholds = [], []
    for i, kick in enumerate(kicks):
        tmax, emax = kick_model.kick_timing_maximum(kick, l, body)
        taus = np.linspace(0.0, periods * T3, samples)
        extra = tmax + T3 * np.arange(0, math.ceil(periods) + 1)
        taus = np.unique(np.concatenate([taus, extra[extra <= periods * T3]]))
        E = kick_model.kick_timing_curve(taus, kick, l, body)
        ax.plot(taus, E, color=_COLORS[i % 4], linestyle="-" if i == 0 else "--",
                label=rf"$E_5(\tau_3)$, {kick} kick")
        maxima.append((tmax, emax))
        thresholds.append(kick_model.wobbling_threshold(kick, l, body))
    for i, (kick, thr) in enumerate(zip(kicks, thresholds)):
        ax.axhline(thr, color=_COLORS[i % 4], linestyle=":", linewidth=1.0,
                   label=rf"$l^2/(2J_y)$ after {kick} = {thr:.1f} J")
    for i, (tmax, emax) in enumerate(maxima):
        ax.plot([tmax], [emax], "o", color=_COLORS[i % 4], markersize=5,
                label=rf"max {emax:.1f} J = {emax / l**2:.4f} $l^2$ at {tmax / T3:.3f} $T_3$")
    lo = min(min(line.get_ydata().min() for line in ax.lines[: len(kicks)]), min(thresholds))
    hi = max(e for _, e in maxima)
    pad = 0.05 * (hi - lo)
    ax.set_ylim(lo - pad, hi + pad)
    ax.set_xlim(0.0, periods * T3)
    ax.axhspan(lo - pad, thresholds[0], color="C0", alpha=0.15, linewidth=0,
               label=rf"wobbling after {kicks[0]}: $E_5 < l^2/(2 J_y)$")
    ax.set_xlabel(r"time in stage 3, $\tau_3$ (s)")
    ax.set_ylabel(r"energy of stage 5, $E_5$ (J)")
    top = ax.secondary_xaxis("top", functions=(lambda t: t / T3, lambda u: u * T3))
    top.set_xlabel(r"$\tau_3 / T_3$")
    ax.set_title(f"fig:E5tk  kick model, l = {l:g} {_MOMENTUM}, " + rf"$T_3$ = {T3:.4f} s", fontsize=10)
    ax.legend(fontsize=7, loc="upper right")
    return fig


# --------------------------------------------------------------------------------------------------
# fig:slowenergies


def E5slow(dive=None, *, somersaults=1.5, twists=5, l=100.0, shape_time=0.25, body=None,  # noqa: E741
           samples: int = 241, **_ignored):
    """fig:E5slow: realistic E_5(tau_3) over one period T_3 (DU rest from L_3(0), then the HL move).

    Lines: [0] the curve (it contains tau_3 = dive.tau3), [1] the vertical dashed line at the maximum
    tau_3 = dive.tau3, [2] the maximum (dive.tau3, dive.energy5) as a marker.
    """
    samples = _check_samples(samples)
    dive = _dive(dive, somersaults, twists, l, shape_time, body)
    _need_nine(dive, "fig:E5slow")
    from .dives import kick_timing_energies

    T3, tau3 = dive.period3, dive.tau3
    taus = np.unique(np.concatenate([np.linspace(0.0, T3, samples), [tau3]]))
    L30 = np.asarray(dive.summaries[2].start)
    E = kick_timing_energies(L30, "DU", taus, "HL", dive.shape_time, body=_body(body))
    fig = _figure(figsize=(6.4, 4.4), layout="constrained")
    ax = fig.add_subplot()
    ax.plot(taus, E, color="C0", label=r"$E_5(\tau_3)$ (DU rest, then HL move)")
    ax.axvline(tau3, color="k", linestyle="--", linewidth=1.0, label=rf"$\tau_3$ = {tau3:.4f} s = {tau3 / T3:.4f} $T_3$")
    ax.plot([tau3], [dive.energy5], "o", color="C3", label=rf"maximum $E_5$ = {dive.energy5:.2f} J")
    ax.set_xlim(0.0, T3)
    ax.set_xlabel(r"time in stage 3, $\tau_3$ (s)")
    ax.set_ylabel(r"energy of stage 5, $E_5$ (J)")
    top = ax.secondary_xaxis("top", functions=(lambda t: t / T3, lambda u: u * T3))
    top.set_xlabel(r"$\tau_3 / T_3$")
    ax.set_title("fig:E5slow  " + _describe(dive), fontsize=9)
    ax.legend(fontsize=8)
    return fig


def E7slow(dive=None, *, somersaults=1.5, twists=5, l=100.0, shape_time=0.25, body=None,  # noqa: E741
           samples: int = 241, **_ignored):
    """fig:E7slow: realistic E_7(tau_5) over one period T_5 (UD rest from L_5(0), then the LH move).

    The dive's tau_5 = (k + f) T_5; the figure shows tau_5 mod T_5. Lines: [0] the curve (it contains
    f T_5), [1] the vertical dashed line at f T_5, [2] the minimum (f T_5, E_7) as a marker, [3] E_3
    (horizontal, dotted): the minimum touches it (a tangency, NOTES.md).
    """
    samples = _check_samples(samples)
    dive = _dive(dive, somersaults, twists, l, shape_time, body)
    _need_nine(dive, "fig:E7slow")
    from .dives import kick_timing_energies

    T5 = dive.period5
    frac = dive.tau5 - dive.whole_periods5 * T5
    taus = np.unique(np.concatenate([np.linspace(0.0, T5, samples), [frac]]))
    L50 = np.asarray(dive.summaries[4].start)
    E = kick_timing_energies(L50, "UD", taus, "LH", dive.shape_time, body=_body(body))
    Emin = float(E[np.searchsorted(taus, frac)])
    fig = _figure(figsize=(6.4, 4.4), layout="constrained")
    ax = fig.add_subplot()
    ax.plot(taus, E, color="C0", label=r"$E_7(\tau_5)$ (UD rest, then LH move)")
    ax.axvline(frac, color="k", linestyle="--", linewidth=1.0,
               label=rf"$\tau_5$ mod $T_5$ = {frac:.4f} s = {frac / T5:.4f} $T_5$")
    ax.plot([frac], [Emin], "o", color="C3", label=rf"minimum $E_7$ = {Emin:.3f} J")
    ax.axhline(dive.energy3, color="C2", linestyle=":", linewidth=1.0, label=rf"$E_3$ = {dive.energy3:.3f} J")
    ax.set_xlim(0.0, T5)
    ax.set_xlabel(r"time in stage 5 mod $T_5$, $\tau_5$ (s)")
    ax.set_ylabel(r"energy of stage 7, $E_7$ (J)")
    top = ax.secondary_xaxis("top", functions=(lambda t: t / T5, lambda u: u * T5))
    top.set_xlabel(r"$\tau_5 / T_5$")
    ax.set_title("fig:E7slow  " + _describe(dive) + f"\n" + rf"$\tau_5$ = ({dive.whole_periods5} + {frac / T5:.4f}) $T_5$",
                 fontsize=9)
    ax.legend(fontsize=8)
    return fig


# --------------------------------------------------------------------------------------------------
# fig:Lqfullcurve


def _stage_marks(ax, stages, bounds, labels=True):
    for b in bounds[1:-1]:
        ax.axvline(b, color="0.3", linestyle="--", linewidth=0.7)
    if labels:
        trans = ax.get_xaxis_transform()
        for k, s in enumerate(stages):
            mid = 0.5 * (bounds[k] + bounds[k + 1])
            ax.text(mid, 1.01, f"{k + 1}\n{s.code}", transform=trans, ha="center", va="bottom", fontsize=6)


def Lqfullcurve(dive=None, *, somersaults=1.5, twists=5, l=100.0, shape_time=0.25, body=None,  # noqa: E741
                samples: int = 2000, **_ignored):
    """fig:Lqfullcurve: L(t) (body frame) and the orientation quaternion q(t) against time, with the
    stage boundaries dashed. Top axes lines [0..2] L_x, L_y, L_z; bottom axes lines [0..3] q_0..q_3,
    sampled at `divecore.trajectory(dive.stages, samples=samples)`'s times."""
    samples = _check_samples(samples)
    dive = _dive(dive, somersaults, twists, l, shape_time, body)
    from .dynamics import trajectory

    path = trajectory(dive.stages, samples=samples, l=dive.l, body=body)
    bounds = _boundaries(dive.stages)
    fig = _figure(figsize=(10.0, 6.4), layout="constrained")
    axL, axq = fig.subplots(2, 1, sharex=True)
    for i, name in enumerate("xyz"):
        axL.plot(path.t, path.L[:, i], color=_COLORS[i], label=rf"$L_{name}$")
    for i in range(4):
        axq.plot(path.t, path.q[:, i], color=_COLORS[i], label=rf"$q_{i}$")
    for ax in (axL, axq):
        _stage_marks(ax, dive.stages, bounds, labels=ax is axL)
        ax.grid(True, linewidth=0.3)
        ax.legend(fontsize=8, loc="lower left", ncol=4)
    axL.set_ylabel(r"$\mathbf{L}(t)$, body frame (" + _MOMENTUM + ")")
    axq.set_ylabel(r"quaternion $q(t)$ (1)")
    axq.set_xlabel(r"time $t$ (s)")
    axq.set_xlim(bounds[0], bounds[-1])
    fig.suptitle("fig:Lqfullcurve  " + _describe(dive), fontsize=9)
    return fig


# --------------------------------------------------------------------------------------------------
# fig:Lsphereall and fig:areas


def _dive_path(dive, samples, body):
    from .dynamics import trajectory

    bounds = _boundaries(dive.stages)
    times = np.unique(np.concatenate([np.linspace(0.0, bounds[-1], samples), bounds]))
    path = trajectory(dive.stages, times, l=dive.l, body=body)
    return path, bounds


def Lsphereall(dive=None, *, somersaults=1.5, twists=5, l=100.0, shape_time=0.25, body=None,  # noqa: E741
               samples: int = 3000, **_ignored):
    """fig:Lsphereall: the dive's L(t) on the L-sphere (left, 3-D) and its Mercator projection (right):
    longitude atan2(L_y, L_x) with the mod 2 pi removed against latitude asin(L_z / l), the stage
    boundaries as black points, the area between the curve and the equator shaded.

    3-D axes lines: [0] the path, [1] the boundary points. Mercator lines: [0] the path (longitude,
    latitude), [1] the stage boundaries (points). The path's times include every stage boundary.
    """
    samples = _check_samples(samples)
    dive = _dive(dive, somersaults, twists, l, shape_time, body)
    path, bounds = _dive_path(dive, samples, body)
    lon, lat = mercator(path.L)
    at = np.searchsorted(path.t, bounds)
    fig = _figure(figsize=(13.0, 5.2))
    gs = fig.add_gridspec(1, 3, width_ratios=[1.0, 0.08, 2.0], left=0.03, right=0.98, bottom=0.12, top=0.88)
    ax3 = _add_3d(fig, gs[0, 0])
    _sphere(ax3, dive.l, "L-sphere")
    ax3.plot(path.L[:, 0], path.L[:, 1], path.L[:, 2], color="C0", linewidth=1.2)
    ax3.plot(path.L[at, 0], path.L[at, 1], path.L[at, 2], "o", color="k", markersize=3)
    ax3.view_init(elev=20, azim=-60)
    ax = fig.add_subplot(gs[0, 2])
    ax.plot(lon, lat, color="C0", linewidth=1.2, label=r"$\mathbf{L}(t)$")
    ax.plot(lon[at], lat[at], "o", color="k", markersize=4, label="stage boundaries")
    _shade_area(ax, lon, lat)
    for k in range(len(dive.stages)):
        i, j = at[k], at[k + 1]
        if j > i:
            m = (i + j) // 2
            ax.annotate(str(k + 1), (lon[m], lat[m]), textcoords="offset points", xytext=(0, 6), fontsize=7,
                        ha="center")
    A = dive.total_area
    ax.plot([], [], "s", color="C0", alpha=0.3, label=rf"area $A$ = {A:.1f} ({A / dive.l**2:.2f} $l^2$)")
    _mercator_axes(ax, "Mercator projection, mod 2" + r"$\pi$" + " removed")
    ax.axhline(0.0, color="0.4", linewidth=0.6)
    ax.legend(fontsize=8, loc="upper center")
    fig.suptitle("fig:Lsphereall  " + _describe(dive), fontsize=9)
    return fig


def areas(dive=None, *, somersaults=1.5, twists=5, l=100.0, shape_time=0.25, body=None,  # noqa: E741
          samples: int = 3000, **_ignored):
    """fig:areas: the stage areas A_i (kg^2 m^4/s^2, the integral of F(L) . dL; A_i / l^2 on the right
    axis) as bars labelled with their values (left), and the Mercator panels of the moving and twisting
    stages 2..(n-1) with each stage's area shaded (right). Left axes: ax.patches are the bars of
    stages 2..(n-1) in order."""
    samples = _check_samples(samples)
    dive = _dive(dive, somersaults, twists, l, shape_time, body)
    path, bounds = _dive_path(dive, samples, body)
    lon, lat = mercator(path.L)
    at = np.searchsorted(path.t, bounds)
    inner = list(range(1, len(dive.stages) - 1))  # stage indices 1..n-2 (stages 2..n-1)
    ncol = min(4, len(inner))
    nrow = math.ceil(len(inner) / ncol)
    fig = _figure(figsize=(12.0, 3.2 + 2.4 * nrow), layout="constrained")
    sub = fig.subfigures(1, 2, width_ratios=[1.0, 1.7])
    ax = sub[0].add_subplot()
    values = [dive.summaries[k].area for k in inner]
    names = [f"$A_{{{k + 1}}}$\n{dive.stages[k].code}" for k in inner]
    bars = ax.bar(range(len(inner)), values, color="C0", alpha=0.7)
    ax.bar_label(bars, labels=[f"{v:.1f}" for v in values], fontsize=7)
    ax.set_xticks(range(len(inner)), names, fontsize=8)
    ax.set_ylabel(r"stage area $A_i$ ((" + _MOMENTUM + r")$^2$)")
    ax.set_yscale("log")
    right = ax.secondary_yaxis("right", functions=(lambda a: a / dive.l**2, lambda u: u * dive.l**2))
    right.set_ylabel(r"$A_i / l^2$ (1)")
    ax.set_title(rf"total $A$ = {dive.total_area:.1f} = {dive.total_area / dive.l**2:.2f} $l^2$", fontsize=9)
    axes = sub[1].subplots(nrow, ncol, squeeze=False)
    for n, k in enumerate(inner):
        a = axes[n // ncol][n % ncol]
        i, j = at[k], at[k + 1] + 1
        a.plot(lon[i:j], lat[i:j], color="C0", linewidth=1.0)
        _shade_area(a, lon[i:j], lat[i:j])
        a.axhline(0.0, color="0.4", linewidth=0.5)
        a.set_title(f"stage {k + 1} {dive.stages[k].code}: $A_{{{k + 1}}}$ = {dive.summaries[k].area:.1f}", fontsize=8)
        a.tick_params(labelsize=6)
        if n // ncol == nrow - 1:
            a.set_xlabel("longitude (rad)", fontsize=7)
        if n % ncol == 0:
            a.set_ylabel("latitude (rad)", fontsize=7)
    for n in range(len(inner), nrow * ncol):
        axes[n // ncol][n % ncol].set_visible(False)
    fig.suptitle("fig:areas  " + _describe(dive), fontsize=9)
    return fig


# --------------------------------------------------------------------------------------------------
# fig:sphereY and fig:rigidorbit


def sphereY(l: float = 100.0, shape: str = "UU", twisting: int = 3, wobbling: int = 3,  # noqa: E741
            body: Body | None = None, samples: int = 400, **_ignored):
    """fig:sphereY: the L-sphere of a rigid shape with the four separatrices of 2E = l^2 / J_y from the
    poles (0, +-l, 0), and `twisting` twisting-somersault and `wobbling` wobbling-somersault orbits.

    Lines (3-D, get_data_3d): [0..3] the separatrix arcs (energy l^2 / (2 J_y)), then the twisting
    orbits, then the wobbling orbits (each one period of `RigidOrbit`), then the poles (0, +-l, 0).
    """
    samples = _check_samples(samples)
    if shape not in SHAPES:
        raise ValueError(f"shape = {shape!r} is not one of {', '.join(SHAPES)}")
    body = _body(body)
    I = np.asarray(body.inertia(*SHAPES[shape]), dtype=float)  # noqa: E741
    p, J = body.principal(*SHAPES[shape])
    Rp = _core.rotation_x(p)
    fig = _figure(figsize=(6.8, 6.4))
    ax = _add_3d(fig, 1, 1, 1)
    _sphere(ax, l)
    for n, arc in enumerate(_principal_separatrices(I, l, samples)):
        ax.plot(arc[:, 0], arc[:, 1], arc[:, 2], color="k", linewidth=1.6, label="separatrices" if n == 0 else None)
    # Twisting orbits: through R_p (0, l cos a, l sin a) (energy above l^2/(2 J_y)); wobbling ones through
    # R_p (l sin a, l cos a, 0) (below).
    for n, a in enumerate(np.linspace(0.25, 1.2, twisting) if twisting else []):
        P, _ = _orbit_points(I, Rp @ np.array([0.0, l * math.cos(a), l * math.sin(a)]), samples)
        ax.plot(P[:, 0], P[:, 1], P[:, 2], color="C3", linewidth=1.0, label="twisting somersault" if n == 0 else None)
    for n, a in enumerate(np.linspace(0.35, 1.2, wobbling) if wobbling else []):
        P, _ = _orbit_points(I, Rp @ np.array([l * math.sin(a), l * math.cos(a), 0.0]), samples)
        ax.plot(P[:, 0], P[:, 1], P[:, 2], color="C0", linewidth=1.0, label="wobbling somersault" if n == 0 else None)
    poles = np.array([[0.0, l, 0.0], [0.0, -l, 0.0]]) @ Rp.T
    ax.plot(poles[:, 0], poles[:, 1], poles[:, 2], "o", color="k", markersize=4, label=r"$(0, \pm l, 0)$")
    ax.view_init(elev=18, azim=-35)
    ax.legend(fontsize=8, loc="upper left")
    ax.set_title(f"fig:sphereY  shape {shape}, l = {l:g} {_MOMENTUM}\n" + r"separatrix $2E = l^2/J_y$"
                 + f" = {l**2 / J[1]:.1f} J", fontsize=9)
    return fig


def _kick_model(l, body):
    body = _body(body)
    X, Y = -body.tilt("LU"), body.tilt("HL")
    ly = np.array([0.0, l, 0.0])
    return body, X, Y, ly


def rigidorbit(l: float = 100.0, body: Body | None = None, samples: int = 400, **_ignored):  # noqa: E741
    """fig:rigidorbit: the orbit L_3(t) of the rigid DU shape through R_x(-X) l (eq:L30), a
    counterclockwise twisting somersault. Lines: [0] the orbit over one period, [1] its start L_3(0),
    [2] the pure somersault l."""
    samples = _check_samples(samples)
    body, X, _, ly = _kick_model(l, body)
    P, orbit = _orbit_points(body.inertia(*SHAPES["DU"]), _core.rotation_x(-X) @ ly, samples)
    fig = _figure(figsize=(6.4, 6.0))
    ax = _add_3d(fig, 1, 1, 1)
    _sphere(ax, l)
    ax.plot(P[:, 0], P[:, 1], P[:, 2], color="k", linewidth=1.6, label=r"$\mathbf{L}_3(t)$")
    ax.plot([P[0, 0]], [P[0, 1]], [P[0, 2]], "o", color="C3", label=r"$\mathbf{L}_3(0) = R_x(-\mathcal{X})\,\mathbf{l}$")
    ax.plot([0.0], [l], [0.0], "o", color="C0", label=r"$\mathbf{l} = (0, l, 0)$")
    k = samples // 8
    ax.quiver(P[k, 0], P[k, 1], P[k, 2], *(P[k + 3] - P[k]) * 4, color="k", linewidth=1.2)
    ax.view_init(elev=15, azim=-50)
    ax.legend(fontsize=8, loc="upper left")
    ax.set_title(f"fig:rigidorbit  DU, l = {l:g} {_MOMENTUM}: " + rf"$E_3$ = {orbit.energy:.1f} J, "
                 + rf"$T_3$ = {orbit.period:.4f} s", fontsize=9)
    return fig


def L3kick(l: float = 100.0, kick: str = "HU", body: Body | None = None, samples: int = 400,  # noqa: E741
           **_ignored):
    """fig:L3kick: the orbit L_3(t) (black) and the family L_5(0; tau_3) = R_x(Theta) L_3(tau_3) of the
    `kick` (HU: Theta = X; blue dashed) on the L-sphere (left) and in the Mercator projection (right),
    with the pure somersault l. Lines on both axes: [0] L_3, [1] the family, [2] l."""
    samples = _check_samples(samples)
    body, X, _, ly = _kick_model(l, body)
    P, orbit = _orbit_points(body.inertia(*SHAPES["DU"]), _core.rotation_x(-X) @ ly, samples)
    F = P @ _core.rotation_x(body.tilt(kick)).T
    fig = _figure(figsize=(12.0, 5.2))
    gs = fig.add_gridspec(1, 3, width_ratios=[1.0, 0.1, 1.3], left=0.03, right=0.98, bottom=0.12, top=0.88)
    ax3 = _add_3d(fig, gs[0, 0])
    _sphere(ax3, l, "L-sphere")
    ax3.plot(P[:, 0], P[:, 1], P[:, 2], color="k", linewidth=1.5, label=r"$\mathbf{L}_3(t)$")
    ax3.plot(F[:, 0], F[:, 1], F[:, 2], color="C0", linestyle="--", linewidth=1.5,
             label=rf"$\mathbf{{L}}_5(0;\tau_3)$ ({kick})")
    ax3.plot([0.0], [l], [0.0], "o", color="k", label=r"$\mathbf{l}$")
    ax3.view_init(elev=15, azim=-50)
    ax3.legend(fontsize=8, loc="upper left")
    ax = fig.add_subplot(gs[0, 2])
    for Q, style in ((P, dict(color="k")), (F, dict(color="C0", linestyle="--"))):
        lon, lat = mercator(Q)
        ax.plot(lon, lat, linewidth=1.5, **style)
    ax.plot([PI / 2], [0.0], "o", color="k")
    _mercator_axes(ax, "Mercator projection")
    fig.suptitle(f"fig:L3kick  l = {l:g} {_MOMENTUM}, " + rf"$T_3$ = {orbit.period:.4f} s", fontsize=9)
    return fig


# --------------------------------------------------------------------------------------------------
# fig:9stagekick, fig:twistorbit, fig:som2twi (kick model)


def _kick_path(stages, l, body, samples):
    """The rest stages of a kick sequence sampled, and the kicks' (before, after) pairs."""
    from .dynamics import run, trajectory

    body = _body(body)
    summary = run(stages, l=l, body=body)
    rests, kicks = [], []
    for s, st in zip(summary.stages, stages):
        if st.kind == "kick":
            kicks.append((np.asarray(s.start), np.asarray(s.end), st.code))
        elif st.duration > 0:
            t = np.linspace(0.0, st.duration, max(3, int(samples * st.duration / max(summary.duration, 1e-300)) + 3))
            P = trajectory([st.with_duration(st.duration)], t, L0=np.asarray(s.start), l=l, body=body).L
            rests.append((P, st.code))
        else:
            rests.append((np.asarray(s.start)[None, :], st.code))
    return summary, rests, kicks


def ninestagekick(somersaults: float = 1.5, twists: int = 5, l: float = 100.0,  # noqa: E741
                  body: Body | None = None, samples: int = 2000, **_ignored):
    """fig:9stagekick: the 9-stage kick-model dive (tab:9stage) on the L-sphere and in the Mercator
    projection: LU takes the equilibrium l to the upper loop (DU), HL to the lower, faster loop (UD),
    LH and HU reverse it. Mercator lines: [0..] the rest stages in order (one line each, stages with
    time only), then the kicks (black dashed, before -> after), then l at the start and end (points)."""
    from . import kick_model

    samples = _check_samples(samples)
    stages = kick_model.nine_stage_sequence(somersaults, twists, l, body)
    summary, rests, kicks = _kick_path(stages, l, body, samples)
    fig = _figure(figsize=(12.0, 5.2))
    gs = fig.add_gridspec(1, 3, width_ratios=[1.0, 0.1, 1.6], left=0.03, right=0.98, bottom=0.12, top=0.88)
    ax3 = _add_3d(fig, gs[0, 0])
    _sphere(ax3, l, "L-sphere")
    ax = fig.add_subplot(gs[0, 2])
    colors = {"UU": "k", "DU": "C3", "UD": "C0", "DD": "C2"}
    last = 0.0
    for n, (P, code) in enumerate(rests):
        lon, lat = mercator(P)
        ax3.plot(P[:, 0], P[:, 1], P[:, 2], color=colors.get(code, "C4"), linewidth=1.4, marker="o" if len(P) == 1 else None)
        # continue the longitude from the previous stage (mod 2 pi removed along the whole dive)
        if n > 0:
            lon = lon + 2 * PI * np.round((last - lon[0]) / (2 * PI))
        ax.plot(lon, lat, color=colors.get(code, "C4"), linewidth=1.4, marker="o" if len(P) == 1 else None,
                label=f"stage {2 * n + 1} {code}")
        last = lon[-1]
    for before, after, code in kicks:
        ax3.plot(*np.stack([before, after]).T, color="k", linestyle="--", linewidth=0.9)
    # the kicks in the Mercator panel, between the stages they join
    lines = list(ax.lines)
    for k, (before, after, code) in enumerate(kicks):
        a, b = lines[k], lines[k + 1]
        ax.plot([a.get_xdata()[-1], b.get_xdata()[0]], [a.get_ydata()[-1], b.get_ydata()[0]], color="k",
                linestyle="--", linewidth=0.9)
        ax.annotate(code, (0.5 * (a.get_xdata()[-1] + b.get_xdata()[0]), 0.5 * (a.get_ydata()[-1] + b.get_ydata()[0])),
                    fontsize=7, xytext=(4, 0), textcoords="offset points")
    first, final = lines[0], lines[-1]
    ax.plot([first.get_xdata()[0], final.get_xdata()[-1]], [first.get_ydata()[0], final.get_ydata()[-1]], "o",
            color="k", markersize=5, label=r"$\mathbf{l}$ (pure somersault)")
    ax3.plot([0.0], [l], [0.0], "o", color="k", markersize=4)
    ax3.view_init(elev=15, azim=-50)
    _mercator_axes(ax, "Mercator projection, mod 2" + r"$\pi$" + " removed")
    ax.legend(fontsize=7, loc="lower left")
    fig.suptitle(f"fig:9stagekick  kick model, {somersaults:g} somersaults, {twists} twists, l = {l:g} {_MOMENTUM}, "
                 f"total time {summary.duration:.4f} s", fontsize=9)
    return fig


def twistorbit(l: float = 100.0, body: Body | None = None, samples: int = 600, **_ignored):  # noqa: E741
    """fig:twistorbit (sec:som2twi), projected on the L_x L_y plane: [0] the orbit L_7(t) (blue, DU),
    [1] the orbit L_R(t) (red, UD) through L_R = R_x(X) l_t, [2] the family L_9(0; tau_7) =
    R_x(Y) L_7(tau_7) (red dashed), [3] the HL kick L_7(tau_7) -> L_R, [4] the UH kick L_R -> l_t,
    [5] l_t = (0, 0, -l)."""
    from . import kick_model

    samples = _check_samples(samples)
    body, X, Y, ly = _kick_model(l, body)
    table = kick_model.som2twi(l, body)
    stages = kick_model.som2twi_sequence(l, body)
    summary = _core_run(stages, l, body)
    L7 = np.asarray(summary.stages[6].start)
    P7, _ = _orbit_points(body.inertia(*SHAPES["DU"]), L7, samples)
    LR = np.asarray(table.meta["L_R"], dtype=float)
    PR, _ = _orbit_points(body.inertia(*SHAPES["UD"]), LR, samples)
    F = P7 @ _core.rotation_x(Y).T
    before, after = np.asarray(summary.stages[7].start), np.asarray(summary.stages[7].end)
    lt = np.array([0.0, 0.0, -l])
    fig = _figure(figsize=(6.4, 6.0), layout="constrained")
    ax = fig.add_subplot()
    ax.plot(P7[:, 0], P7[:, 1], color="C0", label=r"$\mathbf{L}_7(t)$ (DU)")
    ax.plot(PR[:, 0], PR[:, 1], color="C3", label=r"$\mathbf{L}_R(t)$ (UD)")
    ax.plot(F[:, 0], F[:, 1], color="C3", linestyle="--", label=r"$\mathbf{L}_9(0;\tau_7) = R_x(\mathcal{Y})\mathbf{L}_7(\tau_7)$")
    ax.plot([before[0], after[0]], [before[1], after[1]], color="k", linewidth=1.4, label="HL kick")
    ax.plot([LR[0], lt[0]], [LR[1], lt[1]], color="k", linewidth=1.4, linestyle="-.", label="UH kick to $l_t$")
    ax.plot([lt[0]], [lt[1]], "o", color="k", label=r"$\mathbf{l}_t = (0, 0, -l)$")
    ax.set_aspect("equal")
    ax.set_xlabel(r"$L_x$ (" + _MOMENTUM + ")")
    ax.set_ylabel(r"$L_y$ (" + _MOMENTUM + ")")
    ax.grid(True, linewidth=0.3)
    ax.legend(fontsize=7)
    ax.set_title(f"fig:twistorbit  l = {l:g} {_MOMENTUM}, " + rf"$\tau_7$ = {table.meta['tau7']:.5f} s", fontsize=9)
    return fig


def _core_run(stages, l, body):
    from .dynamics import run

    return run(stages, l=l, body=_body(body))


def som2twi(l: float = 100.0, body: Body | None = None, samples: int = 2000, **_ignored):  # noqa: E741
    """fig:som2twi: the pure somersault to pure twist sequence (tab:som2twi) on the L-sphere projected
    onto the L_x L_y plane. Lines: [0..] each stage with time (rests), then the kicks (dashed), then
    the start l and the end l_t."""
    from . import kick_model

    samples = _check_samples(samples)
    stages = kick_model.som2twi_sequence(l, body)
    summary, rests, kicks = _kick_path(stages, l, body, samples)
    fig = _figure(figsize=(6.4, 6.0), layout="constrained")
    ax = fig.add_subplot()
    colors = {"UU": "k", "DU": "C3", "UD": "C0"}
    from matplotlib.patches import Circle

    ax.add_patch(Circle((0, 0), l, fill=False, edgecolor="0.6", linewidth=0.6))
    for P, code in rests:
        if len(P) < 2:
            continue
        ax.plot(P[:, 0], P[:, 1], color=colors.get(code, "C4"), linewidth=1.3, label=f"{code} rest")
    for before, after, code in kicks:
        ax.plot([before[0], after[0]], [before[1], after[1]], color="k", linestyle="--", linewidth=0.9)
        ax.annotate(code, (after[0], after[1]), fontsize=7, xytext=(3, 3), textcoords="offset points")
    ax.plot([0.0], [l], "o", color="C2", label=r"$\mathbf{l} = (0, l, 0)$")
    ax.plot([0.0], [0.0], "s", color="C3", label=r"$\mathbf{l}_t = (0, 0, -l)$")
    ax.set_aspect("equal")
    ax.set_xlim(-1.05 * l, 1.05 * l)
    ax.set_ylim(-1.05 * l, 1.05 * l)
    ax.set_xlabel(r"$L_x$ (" + _MOMENTUM + ")")
    ax.set_ylabel(r"$L_y$ (" + _MOMENTUM + ")")
    ax.grid(True, linewidth=0.3)
    handles, labels = ax.get_legend_handles_labels()
    seen = {}
    for h, lab in zip(handles, labels):
        seen.setdefault(lab, h)
    ax.legend(seen.values(), seen.keys(), fontsize=7)
    ax.set_title(f"fig:som2twi  pure somersault to pure twist, l = {l:g} {_MOMENTUM}", fontsize=9)
    return fig


# --------------------------------------------------------------------------------------------------
# Registry and rendering


FIGURES: dict[str, Callable] = {
    "E5tk": E5tk,
    "E5slow": E5slow,
    "E7slow": E7slow,
    "Lqfullcurve": Lqfullcurve,
    "Lsphereall": Lsphereall,
    "areas": areas,
    "sphereY": sphereY,
    "rigidorbit": rigidorbit,
    "L3kick": L3kick,
    "9stagekick": ninestagekick,
    "twistorbit": twistorbit,
    "som2twi": som2twi,
}
FIGURES.update(BODY_FIGURES)  # fig:model, fig:equilibria, fig:fastkicks, fig:5stage, fig:9stage


def render(name: str, path, *, dpi: float = 150, **options):
    """Draw figure `name` (a key of FIGURES) with `options` and save it to `path`; the format is the
    suffix: .png, .pdf or .svg. Returns the Figure."""
    if name not in FIGURES:
        raise ValueError(f"figure {name!r} is not one of {', '.join(FIGURES)}")
    suffix = os.path.splitext(os.fspath(path))[1].lower().lstrip(".")
    if suffix not in FORMATS:
        raise ValueError(f"path {os.fspath(path)!r}: the format .{suffix} is not one of .png, .pdf, .svg")
    unknown = sorted(set(options) - _option_names())
    if unknown:
        raise TypeError(f"render(): unknown option(s) {unknown}; the figures take {sorted(_option_names())}")
    fig = FIGURES[name](**options)
    fig.savefig(path, format=suffix, dpi=dpi)
    return fig


@functools.lru_cache(maxsize=1)
def _option_names() -> frozenset[str]:
    """Every keyword some figure takes (each figure ignores the others' options, so that one set of
    dive options serves all)."""
    import inspect

    names = set()
    for f in FIGURES.values():
        names |= {p.name for p in inspect.signature(f).parameters.values() if p.kind is not p.VAR_KEYWORD}
    return frozenset(names)
