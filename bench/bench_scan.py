"""Benchmark 2: the realistic kick-timing scan E5(tau3), microseconds per timing.

After the LU move from L = (0, l, 0) (computed once), for each tau3 in [0, 0.1]: the rigid DU stage
for tau3, then the HL move (tau_shape = 0.25 s, cubic arms), ending with E5 = L . I(UD)^-1 L / 2;
rtol = atol = 1e-10. Methods, all measured in this run (the machines are shared and noisy: only the
ratios are comparable between runs):

  (a) scipy solve_ivp (RK45) with a numpy right-hand side as a Python user would write it: I and A
      built as numpy arrays from the closed forms of app:components, np.linalg.solve, np.cross;
  (b) solve_ivp with a plain-float closed-form right-hand side (math module, 2x2 block by hand);
  (c) a plain C++ Dormand-Prince loop, bench/plain_dopri.cpp, compiled here with g++ -O2 -std=c++17
      (cached by source hash), run as a subprocess that times itself with std::chrono;
  (d) divecore: kick_timing_energies (exact rigid stage, library integrator for the move) and, when
      the package has it, divecore.scan_e5(taus, realistic=True, ...).

(a), (b) and (c) integrate the rigid stage numerically too, as a user would. scipy runs on an
evenly spaced subset of the timings (--scipy-timings); (c) and (d) on all of them (--timings).
E5 of every method is compared with divecore's on the timings both computed.

    python bench/bench_scan.py [--timings 2000] [--scipy-timings 24] [--repeat 3]
"""

from __future__ import annotations

import argparse
import hashlib
import math
import os
import shutil
import subprocess
import tempfile
import time
from pathlib import Path

import numpy as np
from scipy.integrate import solve_ivp

import divecore

HERE = Path(__file__).resolve().parent
L_MOMENTUM = 100.0
SHAPE_TIME = 0.25
RTOL = ATOL = 1e-10
PI = math.pi
A = divecore.Body.frohlich().abduction_constants()  # a0..a7 of app:components, from the segment data

# Shape schedules (alpha_l0, alpha_l1, alpha_r0, alpha_r1): LU lowers the left arm, HL raises the left
# arm while lowering the right one; DU = (0, pi) at rest; E5 at UD = (pi, 0).
LU = (PI, 0.0, PI, PI)
HL = (0.0, PI, PI, 0.0)
DU = (0.0, PI)
UD = (PI, 0.0)


def cubic(t, a0, a1, tau):
    """alpha(t) = a0 + (a1 - a0)(3 s^2 - 2 s^3), s = t / tau, and its rate."""
    s = t / tau
    return a0 + (a1 - a0) * (3 * s * s - 2 * s * s * s), (a1 - a0) * (6 * s - 6 * s * s) / tau


# ---------------------------------------------------------------------------------------------- (a)
def numpy_inertia(al, ar):
    a0, a1, a2, a3, a4, a5, a6, _a7 = A
    cp, sp = np.cos(al) + np.cos(ar), np.sin(al) + np.sin(ar)
    cm, sm = np.cos(al) - np.cos(ar), np.sin(al) - np.sin(ar)
    c2p, s2m = np.cos(2 * al) + np.cos(2 * ar), np.sin(2 * al) - np.sin(2 * ar)
    ixx = a0 - 2 * a1 * cp + 2 * a2 * sp - 2 * a3 * np.cos(al + ar)
    iyy = a5 - 2 * a1 * cp + a4 * c2p - 2 * a3 * np.cos(al) * np.cos(ar)
    izz = a6 + 2 * a2 * sp - a4 * c2p + 2 * a3 * np.sin(al) * np.sin(ar)
    iyz = a2 * cm - a1 * sm + a4 * s2m - a3 * np.sin(al - ar)
    return np.array([[ixx, 0.0, 0.0], [0.0, iyy, iyz], [0.0, iyz, izz]])


def numpy_shift(al, ar, dal, dar):
    _a0, a1, a2, a3, _a4, _a5, _a6, a7 = A
    coef_l = a7 - a1 * np.cos(al) + a2 * np.sin(al) - a3 * np.cos(al + ar)
    coef_r = -a7 + a1 * np.cos(ar) - a2 * np.sin(ar) + a3 * np.cos(al + ar)
    return np.array([coef_l * dal + coef_r * dar, 0.0, 0.0])


def numpy_rhs(schedule, tau):
    def f(t, L):
        if tau > 0:
            al, dal = cubic(t, schedule[0], schedule[1], tau)
            ar, dar = cubic(t, schedule[2], schedule[3], tau)
        else:
            al, ar, dal, dar = schedule[0], schedule[2], 0.0, 0.0
        omega = np.linalg.solve(numpy_inertia(al, ar), L - numpy_shift(al, ar, dal, dar))
        return np.cross(L, omega)

    return f


def numpy_energy(L, shape):
    return 0.5 * L @ np.linalg.solve(numpy_inertia(*shape), L)


# ---------------------------------------------------------------------------------------------- (b)
def closed_omega(L0, L1, L2, al, ar, dal, dar):
    a0, a1, a2, a3, a4, a5, a6, a7 = A
    cl, cr, sl, sr = math.cos(al), math.cos(ar), math.sin(al), math.sin(ar)
    c2p = math.cos(2 * al) + math.cos(2 * ar)
    cs = math.cos(al + ar)
    ixx = a0 - 2 * a1 * (cl + cr) + 2 * a2 * (sl + sr) - 2 * a3 * cs
    iyy = a5 - 2 * a1 * (cl + cr) + a4 * c2p - 2 * a3 * cl * cr
    izz = a6 + 2 * a2 * (sl + sr) - a4 * c2p + 2 * a3 * sl * sr
    iyz = a2 * (cl - cr) - a1 * (sl - sr) + a4 * (math.sin(2 * al) - math.sin(2 * ar)) - a3 * math.sin(al - ar)
    mx = L0 - ((a7 - a1 * cl + a2 * sl - a3 * cs) * dal + (-a7 + a1 * cr - a2 * sr + a3 * cs) * dar)
    det = iyy * izz - iyz * iyz
    return mx / ixx, (izz * L1 - iyz * L2) / det, (iyy * L2 - iyz * L1) / det


def closed_rhs(schedule, tau):
    l0, l1, r0, r1 = schedule
    if tau > 0:
        def f(t, L):
            s = t / tau
            p, dp = 3 * s * s - 2 * s * s * s, (6 * s - 6 * s * s) / tau
            x, y, z = L
            wx, wy, wz = closed_omega(x, y, z, l0 + (l1 - l0) * p, r0 + (r1 - r0) * p, (l1 - l0) * dp, (r1 - r0) * dp)
            return [y * wz - z * wy, z * wx - x * wz, x * wy - y * wx]
    else:
        def f(t, L):
            x, y, z = L
            wx, wy, wz = closed_omega(x, y, z, l0, r0, 0.0, 0.0)
            return [y * wz - z * wy, z * wx - x * wz, x * wy - y * wx]
    return f


def closed_energy(L, shape):
    w = closed_omega(L[0], L[1], L[2], shape[0], shape[1], 0.0, 0.0)
    return 0.5 * (L[0] * w[0] + L[1] * w[1] + L[2] * w[2])


# ------------------------------------------------------------------------------------ scipy driver
def scipy_scan(rhs_factory, energy, taus):
    """E5 for each tau with solve_ivp RK45; returns (E5, seconds, (rhs calls, of them in the rest) per timing, L3)."""
    lu = solve_ivp(rhs_factory(LU, SHAPE_TIME), (0, SHAPE_TIME), [0.0, L_MOMENTUM, 0.0], rtol=RTOL, atol=ATOL)
    L3 = lu.y[:, -1]
    rest = rhs_factory((DU[0], DU[0], DU[1], DU[1]), 0.0)
    move = rhs_factory(HL, SHAPE_TIME)
    out = np.empty(len(taus))
    calls = rest_calls = 0
    start = time.perf_counter()
    for k, tau in enumerate(taus):
        L = L3
        if tau > 0:
            r = solve_ivp(rest, (0, tau), L, rtol=RTOL, atol=ATOL)
            L, rest_calls = r.y[:, -1], rest_calls + r.nfev
        r = solve_ivp(move, (0, SHAPE_TIME), L, rtol=RTOL, atol=ATOL)
        calls += r.nfev
        out[k] = energy(r.y[:, -1], UD)
    seconds = time.perf_counter() - start
    n = len(taus)
    return out, seconds, ((calls + rest_calls) / n, rest_calls / n), L3


# ---------------------------------------------------------------------------------------------- (c)
def plain_cpp_binary() -> Path:
    source = HERE / "plain_dopri.cpp"
    digest = hashlib.sha256(source.read_bytes()).hexdigest()[:16]
    cache = Path(tempfile.gettempdir()) / "divecore-bench"
    binary = cache / f"plain_dopri-{digest}"
    if not binary.exists():
        cache.mkdir(parents=True, exist_ok=True)
        compiler = os.environ.get("CXX", "g++")
        if shutil.which(compiler) is None:
            raise SystemExit(f"bench_scan: no C++ compiler ({compiler}) for baseline (c)")
        tmp = binary.with_suffix(f".tmp{os.getpid()}")
        subprocess.run([compiler, "-O2", "-std=c++17", "-o", str(tmp), str(source)], check=True)
        tmp.replace(binary)
    return binary


def plain_cpp_scan(taus, repeat):
    """E5 for each tau from bench/plain_dopri.cpp; returns (E5, seconds, (rhs calls, in the rest) per timing, L3)."""
    numbers = [L_MOMENTUM, *A, SHAPE_TIME, RTOL, ATOL, repeat, len(taus), *taus]
    text = " ".join(repr(float(x)) if not isinstance(x, int) else str(x) for x in numbers)
    run = subprocess.run([str(plain_cpp_binary())], input=text, capture_output=True, text=True, check=True)
    lines = run.stdout.splitlines()
    L3 = np.array([float(v) for v in lines[0].split()[1:]])
    seconds = float(lines[1].split()[1]) * 1e-6
    calls, rest_calls = (int(v) for v in lines[2].split()[1:3])
    energies = np.array([float(v) for v in lines[3:]])
    return energies, seconds, (calls / len(taus), rest_calls / len(taus)), L3


# ---------------------------------------------------------------------------------------------- (d)
def best_of(f, repeat):
    best, value = float("inf"), None
    for _ in range(repeat):
        start = time.perf_counter()
        value = f()
        best = min(best, time.perf_counter() - start)
    return value, best


def divecore_rhs_calls(L3, taus, samples=20):
    """Right-hand-side calls per timing of divecore's move (its rigid stage is exact: 0 calls)."""
    orbit = divecore.RigidOrbit(divecore.Body.frohlich().inertia(*DU), L3)
    picks = taus[np.linspace(0, len(taus) - 1, min(samples, len(taus))).astype(int)]
    move = [divecore.Stage.move("HL", SHAPE_TIME)]
    calls = [divecore.run(move, orbit(float(t)), exact_rigid=True).stages[0].rhs_calls for t in picks]
    return float(np.mean(calls))


def fmt(x: float) -> str:
    return "n/a" if math.isnan(x) else f"{x:.1f}"


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--timings", type=int, default=2000, help="timings for divecore and plain C++ (default 2000)")
    parser.add_argument("--scipy-timings", type=int, default=24, help="timings for the scipy baselines (default 24)")
    parser.add_argument("--repeat", type=int, default=3, help="best of this many runs for divecore and C++")
    args = parser.parse_args()
    taus = np.linspace(0.0, 0.1, args.timings)
    subset = np.unique(np.linspace(0, args.timings - 1, min(args.scipy_timings, args.timings)).round().astype(int))
    print(f"realistic kick-timing scan E5(tau3), tau3 in [0, 0.1], l = {L_MOMENTUM:g}, tau_shape = {SHAPE_TIME}, "
          f"rtol = atol = {RTOL:g}")
    print(f"{args.timings} timings for divecore and plain C++ (best of {args.repeat}), "
          f"{len(subset)} for scipy (one run)\n")

    L3 = divecore.run([divecore.Stage.move("LU", SHAPE_TIME)]).end
    results = {}  # name -> (E5 on its taus, indices into taus, us per timing, rhs calls per timing)

    energies, seconds = best_of(lambda: divecore.kick_timing_energies(L3, "DU", taus, "HL", SHAPE_TIME), args.repeat)
    reference = np.asarray(energies)
    results["(d) divecore.kick_timing_energies"] = (reference, np.arange(len(taus)), 1e6 * seconds / len(taus),
                                                   (divecore_rhs_calls(L3, taus), 0.0))
    if hasattr(divecore, "scan") and hasattr(divecore, "scan_e5"):
        scan, seconds = best_of(lambda: divecore.scan_e5(taus, realistic=True, l=L_MOMENTUM, shape_time=SHAPE_TIME,
                                                          threads=None), args.repeat)
        calls = getattr(scan, "rhs_calls", None)  # a total over the scan, or one count per timing
        if calls is None:
            calls = float("nan")
        elif np.ndim(calls) == 0:
            calls = float(calls) / len(taus)
        else:
            calls = float(np.mean(calls))
        calls = (calls, float("nan"))
        results["(d) divecore.scan_e5"] = (np.asarray(scan.energy), np.arange(len(taus)),
                                           1e6 * seconds / len(taus), calls)
        scan1, seconds1 = best_of(lambda: divecore.scan_e5(taus, realistic=True, l=L_MOMENTUM, shape_time=SHAPE_TIME,
                                                            threads=1), args.repeat)
        results["(d) divecore.scan_e5 threads=1"] = (np.asarray(scan1.energy), np.arange(len(taus)),
                                                     1e6 * seconds1 / len(taus), calls)

    energies, seconds, calls, L3c = plain_cpp_scan(taus, args.repeat)
    results["(c) plain C++ Dormand-Prince"] = (energies, np.arange(len(taus)), 1e6 * seconds / len(taus), calls)
    energies, seconds, calls, L3b = scipy_scan(closed_rhs, closed_energy, taus[subset])
    results["(b) solve_ivp, closed-form float rhs"] = (energies, subset, 1e6 * seconds / len(subset), calls)
    energies, seconds, calls, L3a = scipy_scan(numpy_rhs, numpy_energy, taus[subset])
    results["(a) solve_ivp, numpy rhs"] = (energies, subset, 1e6 * seconds / len(subset), calls)

    base_name = "(d) divecore.scan_e5" if "(d) divecore.scan_e5" in results else "(d) divecore.kick_timing_energies"
    base_us = results[base_name][2]
    print(f"{'method':40s} {'timings':>8s} {'us/timing':>11s} {'rhs calls/timing (rest)':>24s} "
          f"{'/ ' + base_name[4:]:>30s} {'max rel diff E5':>16s}")
    worst = 0.0
    for name, (values, where, us, calls) in results.items():
        diff = float(np.max(np.abs(values - reference[where]) / np.abs(reference[where])))
        worst = max(worst, diff)
        print(f"{name:40s} {len(where):8d} {us:11.1f} {fmt(calls[0]):>14s} ({fmt(calls[1]):>6s}) "
              f"{us / base_us:30.1f} {diff:16.2e}")
    for label, L in (("(c)", L3c), ("(b)", L3b), ("(a)", L3a)):
        print(f"L3(0) after LU, {label} against divecore: {np.max(np.abs(L - L3)) / L_MOMENTUM:.1e} relative")
    i = int(np.argmax(reference))
    print(f"\nmax E5 = {reference[i]:.6f} at tau3 = {taus[i]:.5f} s (divecore)")
    print(f"ratios method / {base_name[4:]} (time per timing, same run):")
    for name in results:
        if name != base_name:
            print(f"  {name:40s} {results[name][2] / base_us:9.1f}x")
    one = "(d) divecore.scan_e5 threads=1"
    if one in results:
        c = results["(c) plain C++ Dormand-Prince"][2]
        print(f"single-thread: (c) / scan_e5 threads=1 = {c / results[one][2]:.1f}x, "
              f"(b) / it = {results['(b) solve_ivp, closed-form float rhs'][2] / results[one][2]:.0f}x")
    print(f"all methods agree on E5 to {worst:.2e} relative (required 1e-8): {'OK' if worst < 1e-8 else 'FAIL'}")
    if worst >= 1e-8:
        raise SystemExit(1)


if __name__ == "__main__":
    main()
