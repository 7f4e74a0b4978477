"""A viscosity x neighbour-search sweep of the dam break on a local dask cluster.

    python python/examples/sweep_dask.py [--workers 2] [--steps 200]

Each variant is one task (`client.map` with retries, so a lost worker's task runs again);
the rows are what `spherode.sweep` returns serially, apart from the timing columns.
"""

from __future__ import annotations

import argparse
import time
from pathlib import Path

import spherode

HERE = Path(__file__).resolve().parent
PIPELINE = HERE.parent.parent / "pipelines" / "dam_break.ron"


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--workers", type=int, default=2)
    ap.add_argument("--steps", type=int, default=200)
    ap.add_argument("--serial", action="store_true", help="no cluster, for comparison")
    args = ap.parse_args()

    vary = {"sph.viscosity": [0.0005, 0.001, 0.002, 0.004],
            "sph.neighbor_search.kind": ["sorted_grid", "hash_grid"]}
    pipeline = spherode.Pipeline.load(PIPELINE)
    t0 = time.perf_counter()
    if args.serial:
        rows = spherode.sweep(pipeline, vary, steps=args.steps)
    else:
        from dask.distributed import Client, LocalCluster

        # One thread per worker: each simulation already uses rayon across the cores.
        with LocalCluster(n_workers=args.workers, threads_per_worker=1, processes=True,
                          dashboard_address=None) as cluster, Client(cluster) as client:
            t0 = time.perf_counter()
            rows = spherode.sweep(pipeline, vary, client=client, steps=args.steps, retries=2)
    wall = time.perf_counter() - t0
    print(f"{'variant':<24} {'kinetic_energy':>14} {'density_error':>13} {'ms/step':>8}")
    for r in rows:
        print(f"{r['label']:<24} {r['kinetic_energy']:>14.6g} {r['density_error']:>13.5f} "
              f"{r['ms_per_step']:>8.2f}")
    where = "serial" if args.serial else f"{args.workers} workers"
    print(f"{len(rows)} variants, {args.steps} steps each, {where}: {wall:.2f} s")


if __name__ == "__main__":
    main()
