"""A 2-D sweep l x tau_3 over dask.distributed: each task is one native scan call; and whole dives.

    pip install "dask[distributed]"     # an optional extra: divecore[dask]
    python bench/dask_sweep.py [--workers 2] [--l 80 140 7] [--tau3 0 0.1 2000] [--somersaults 2.5] [--twists 4 7]

Runs E_5(tau_3) (fig:E5slow: the LU move from (0, l, 0), the DU rest for tau_3, the HL move) for
every l, on a LocalCluster, one task per value of l (the scan functions and their arguments pickle),
then the same grid in this process with divecore.scan, and checks both are identical. Then builds a
dive (2.5 somersaults by default) for each number of twists at each l, one build_dive per task (the
DiveResults come back pickled), and checks them bit for bit against the same dives built here.
"""

from __future__ import annotations

import argparse
import pickle
import time

import numpy as np

import divecore


def e5_row(l: float, taus: np.ndarray) -> np.ndarray:
    """One task: E_5 over tau_3 at angular momentum l (a native scan on the worker's threads)."""
    return divecore.scan_e5(taus, l=l, threads=1).energy


def same_dive(a: divecore.DiveResult, b: divecore.DiveResult) -> bool:
    """Bit for bit: their pickles (every field of the dive, its stages and summaries) are the same bytes."""
    return pickle.dumps(a) == pickle.dumps(b) and a.to_dict() == b.to_dict()


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--workers", type=int, default=2)
    parser.add_argument("--l", type=float, nargs=3, default=[80.0, 140.0, 7], metavar=("FROM", "TO", "N"))
    parser.add_argument("--tau3", type=float, nargs=3, default=[0.0, 0.1, 2000], metavar=("FROM", "TO", "N"))
    parser.add_argument("--somersaults", type=float, default=2.5)
    parser.add_argument("--twists", type=int, nargs=2, default=[4, 7], metavar=("FROM", "TO"))
    args = parser.parse_args()
    try:
        from dask.distributed import Client, LocalCluster
    except ImportError:
        raise SystemExit("this example needs dask.distributed: pip install 'dask[distributed]'") from None
    ls = np.linspace(args.l[0], args.l[1], int(args.l[2]))
    taus = np.linspace(args.tau3[0], args.tau3[1], int(args.tau3[2]))

    start = time.perf_counter()
    with LocalCluster(n_workers=args.workers, threads_per_worker=1, processes=True,
                      dashboard_address=None) as cluster, Client(cluster) as client:
        futures = [client.submit(e5_row, l, taus, pure=False) for l in ls]
        distributed = np.vstack(client.gather(futures))
        t_distributed = time.perf_counter() - start
        requests = [(n, l) for n in range(args.twists[0], args.twists[1] + 1) for l in ls]
        start = time.perf_counter()
        tasks = [client.submit(divecore.build_dive, args.somersaults, n, l, pure=False) for n, l in requests]
        dives = client.gather(tasks)
        t_dives = time.perf_counter() - start

    start = time.perf_counter()
    local = np.vstack([divecore.scan_e5(taus, l=l).energy for l in ls])
    t_local = time.perf_counter() - start
    same = np.array_equal(distributed, local)
    best = np.unravel_index(np.argmax(distributed / ls[:, None] ** 2), distributed.shape)
    print(f"grid {ls.size} x {taus.size}: dask {t_distributed:.2f} s (with cluster start-up), "
          f"one process {t_local:.2f} s; identical: {same}")
    print(f"largest E5 / l^2 = {distributed[best] / ls[best[0]] ** 2:.6f} at l = {ls[best[0]]:.1f}, "
          f"tau3 = {taus[best[1]]:.5f} s")
    local_dives = [divecore.build_dive(args.somersaults, n, l) for n, l in requests]
    same_dives = all(same_dive(a, b) for a, b in zip(dives, local_dives))
    print(f"{len(dives)} dives ({args.somersaults:g} somersaults, {args.twists[0]}..{args.twists[1]} twists, every l): "
          f"dask {t_dives:.2f} s; identical to one process: {same_dives}")
    if not same:
        raise SystemExit("the distributed sweep differs from the single-process run")
    if not same_dives:
        raise SystemExit("the dives built on the workers differ from those built in this process")


if __name__ == "__main__":
    main()
