#!/usr/bin/env python3
"""fleet-mpi on this machine: ranks x threads per rank, slab and block, on one volume file.

Runs `mpirun -np R fleet-mpi FILE --value V --threads T --decompose D --stats S -q` for every
combination, REPS times each (the median run by total time is kept), and prints a Markdown
table: total wall time, the slowest rank's read and contour times, cells and MiB read per rank.
Ranks are not bound to cores (OpenMPI binds each to one core by default, which would leave a
rank's SMP threads one core); ranks beyond the cores are oversubscribed, with OpenMPI told to
yield when idle (its ranks otherwise spin in collectives and steal the cores the others compute
on).

  python3 bench/mpi_scaling.py --fleet-mpi build/release/src/mpi/fleet-mpi --input g.raw \
      --value 0 --configs 1x1,1x2,2x1,2x2,4x1 --reps 3
"""
import argparse
import json
import os
import statistics
import subprocess
import sys
import tempfile


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--fleet-mpi", required=True)
    ap.add_argument("--input", required=True)
    ap.add_argument("--value", required=True)
    ap.add_argument("--configs", default="1x1,1x2,2x1,2x2,4x1")
    ap.add_argument("--decompositions", default="slab,block")
    ap.add_argument("--reps", type=int, default=3)
    args = ap.parse_args()
    env = dict(os.environ, OMPI_ALLOW_RUN_AS_ROOT="1", OMPI_ALLOW_RUN_AS_ROOT_CONFIRM="1")
    print("| ranks x threads | decomposition | total ms | slowest read ms | slowest contour ms "
          "| cells per rank (M) | MiB read per rank | triangles |")
    print("|---|---|---|---|---|---|---|---|")
    for how in args.decompositions.split(","):
        for cfg in args.configs.split(","):
            ranks, threads = (int(x) for x in cfg.split("x"))
            runs = []
            for _ in range(args.reps):
                with tempfile.NamedTemporaryFile(suffix=".json") as st:
                    cmd = ["mpirun", "--oversubscribe", "--bind-to", "none",
                           "--mca", "mpi_yield_when_idle", "1",
                           "-np", str(ranks), args.fleet_mpi, args.input, "--value", args.value,
                           "--threads", str(threads), "--decompose", how, "--stats", st.name,
                           "-q"]
                    subprocess.run(cmd, check=True, env=env, stdout=subprocess.DEVNULL)
                    with open(st.name) as f:
                        runs.append(json.load(f))
            runs.sort(key=lambda r: r["seconds_total"])
            r = runs[len(runs) // 2]
            pr = r["per_rank"]
            cells = "/".join(f"{p['cells'] / 1e6:.1f}" for p in pr)
            mib = "/".join(f"{p['bytes_read'] / 2**20:.0f}" for p in pr)
            print(f"| {ranks} x {threads} | {how} | {1e3 * r['seconds_total']:.0f} "
                  f"| {1e3 * max(p['seconds_read'] for p in pr):.0f} "
                  f"| {1e3 * max(p['seconds_contour'] for p in pr):.0f} | {cells} | {mib} "
                  f"| {r['triangles']} |")
            sys.stdout.flush()


if __name__ == "__main__":
    main()
