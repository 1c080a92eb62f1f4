"""Running stages: the shape-changing dynamics of sec:513XD and app:eoo (the loops run in C++)."""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from . import _core
from ._core import Body, SequenceSummary, Stage
from .bodies import resolve_body

__all__ = ["Trajectory", "run", "trajectory"]


def _start(body: Body | None, L0, l: float, orientation):
    body = resolve_body(body)
    if L0 is None:
        if not np.isfinite(l) or l <= 0:
            raise ValueError(f"l = {l} is outside (0, inf)")
        L0 = np.array([0.0, l, 0.0])
    L0 = np.asarray(L0, dtype=float)
    if L0.shape != (3,):
        raise ValueError(f"L0 must have shape (3,), got {L0.shape}")
    if orientation is None:
        # l along the spatial y axis with no somersault; on the body z axis (a pure twist) that gauge
        # is singular, and the identity is used.
        on_axis = np.hypot(L0[0], L0[1]) <= 1e-12 * np.linalg.norm(L0)
        q0 = np.array([1.0, 0.0, 0.0, 0.0]) if on_axis else _core.aligned_orientation(L0)
    else:
        q0 = np.asarray(orientation, dtype=float)
    if q0.shape != (4,):
        raise ValueError(f"orientation must be a quaternion of shape (4,), got {q0.shape}")
    return body, L0, q0


def run(
    stages: Sequence[Stage],
    L0=None,
    *,
    l: float = 100.0,
    body: Body | None = None,
    orientation=None,
    rtol: float = 1e-10,
    atol: float = 1e-10,
    exact_rigid: bool = False,
    max_steps: int = 1_000_000,
) -> SequenceSummary:
    """Run `stages` one after another from L0 (default (0, l, 0), pure somersault) and summarise.

    orientation: the start quaternion (q0, q1, q2, q3); default the one with R(q) L0 = |L0| e_y and
    no somersault (the identity for L0 = (0, l, 0)). Each stage's summary has tab:513XD's columns:
    energy E_i (eq:averageE as corrected in NOTES.md), period, duration, area A_i, dynamic phase
    2 E_i tau_i / l, somersaults m_i and twists n_i; the totals follow. exact_rigid evaluates rest
    stages from the exact solution instead of integrating them.
    """
    body, L0, q0 = _start(body, L0, l, orientation)
    return _core._run_sequence(body, list(stages), L0, q0, rtol, atol, exact_rigid, max_steps)


@dataclass(frozen=True)
class Trajectory:
    """The motion sampled at times t (s): L (N, 3) in the body frame, q (N, 4) with R(q) body -> space,
    the shape (N, coordinates), Omega (N, 3) and the index of the stage of each sample."""

    t: np.ndarray
    L: np.ndarray
    q: np.ndarray
    shape: np.ndarray
    omega: np.ndarray
    stage: np.ndarray


def trajectory(
    stages: Sequence[Stage],
    times=None,
    L0=None,
    *,
    samples: int = 500,
    l: float = 100.0,
    body: Body | None = None,
    orientation=None,
    rtol: float = 1e-10,
    atol: float = 1e-10,
    max_steps: int = 1_000_000,
) -> Trajectory:
    """The dense trajectory of `stages` at the given ascending times (default: `samples` equally
    spaced times over the whole sequence), from the integrator's dense output."""
    body, L0, q0 = _start(body, L0, l, orientation)
    stages = list(stages)
    if times is None:
        if samples < 2:
            raise ValueError(f"samples = {samples} is outside [2, inf)")
        total = sum(s.duration for s in stages)
        times = np.linspace(0.0, total, samples)
    times = np.asarray(times, dtype=float)
    if times.ndim != 1:
        raise ValueError(f"times must be one-dimensional, got shape {times.shape}")
    data = _core._sample_sequence(body, stages, L0, q0, times.tolist(), rtol, atol, max_steps)
    return Trajectory(**data)
