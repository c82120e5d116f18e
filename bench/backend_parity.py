#!/usr/bin/env python3
"""Fleet's OpenMP backend against its TBB backend, cell by cell, in alternating processes.

Runs each benchmark --runs times per backend, the two backends taking turns (tbb, openmp, then
openmp, tbb, ...), so that a slow spell of a shared machine falls on both; takes each cell's
median over the runs and prints OpenMP / TBB per cell, sorted, with the worst last. A single
pair of runs is not enough on a noisy VM: a sub-millisecond cell moves by 10 to 40% from one
run to the next on either backend.

Benchmarks (each run with --fleet-backend tbb or openmp; --threads 2):
  fe3d         bench_fe3d_vs_vtk --sizes 256 --reps 9 --min-ms 150   (Fleet's column)
  fe2d         bench_fe2d_vs_vtk --sizes 4096 --reps 9                (Fleet's rows)
  interactive  bench_interactive --sizes 256 --fields sphere,gyroid,wavelet,mri --no-vtk
               --paced-rounds 0 --baseline-ms 0 --reps 9           (every level, scrub, budget)

usage: python3 bench/backend_parity.py [--bench-dir build/release/bench] [--runs 6]
       [--only fe3d,fe2d,interactive]
"""
import argparse
import collections
import re
import statistics
import subprocess
import sys

p = argparse.ArgumentParser()
p.add_argument("--bench-dir", default="build/release/bench")
p.add_argument("--runs", type=int, default=6, help="runs per backend and benchmark")
p.add_argument("--only", default="fe3d,fe2d,interactive")
a = p.parse_args()


def fe3d_cells(out):
    """'sphere 256^3 threads 2 normals on fresh' -> Fleet's ms."""
    for line in out.splitlines():
        m = re.search(r"fleet\s+([\d.]+) ms", line)
        if m:
            key = re.sub(r"\s+tris\s+\d+", "", re.sub(r"\s+", " ", line[:m.start()])).strip()
            yield key, float(m.group(1))


def fe2d_cells(out):
    for line in out.splitlines():
        m = re.search(r"median\s+([\d.]+) ms", line)
        if m and "Fleet" in line:
            yield re.sub(r"\s+", " ", line[:line.index("segments")]).strip(), float(m.group(1))


def interactive_cells(out):
    field = None
    for line in out.splitlines():
        m = re.match(r"^(\S+) \S+\s+iso", line)
        if m:
            field = m.group(1)
            continue
        if m := re.search(r"full resolution \(k=1\)\s+([\d.]+) ms", line):
            yield f"{field} full", float(m.group(1))
        elif m := re.search(r"k=(\d) strided, compact copy\s+([\d.]+) ms", line):
            yield f"{field} k={m.group(1)} compact copy", float(m.group(2))
        elif m := re.search(r"k=(\d) strided in place\s+([\d.]+) ms .*averaged\s+([\d.]+) ms", line):
            yield f"{field} k={m.group(1)} in place", float(m.group(2))
            yield f"{field} k={m.group(1)} averaged", float(m.group(3))
        elif m := re.search(r"scrub, 20 values: per step median ([\d.]+) ms", line):
            yield f"{field} scrub", float(m.group(1))
        elif m := re.search(r"frame budget .* request median ([\d.]+) ms", line):
            yield f"{field} frame budget", float(m.group(1))


BENCHES = {
    "fe3d": (["bench_fe3d_vs_vtk", "--sizes", "256", "--threads", "2", "--reps", "9",
              "--min-ms", "150"], fe3d_cells),
    "fe2d": (["bench_fe2d_vs_vtk", "--sizes", "4096", "--threads", "2", "--reps", "9"],
             fe2d_cells),
    "interactive": (["bench_interactive", "--sizes", "256", "--fields", "sphere,gyroid,wavelet,mri",
                     "--no-vtk", "--paced-rounds", "0", "--baseline-ms", "0", "--reps", "9"],
                    interactive_cells),
}

worst = 0.0
for name in a.only.split(","):
    if name not in BENCHES:
        sys.exit(f"backend_parity: no benchmark '{name}' (fe3d, fe2d, interactive)")
    cmd, parse = BENCHES[name]
    cells = {"tbb": collections.defaultdict(list), "openmp": collections.defaultdict(list)}
    for r in range(a.runs):
        for backend in (["tbb", "openmp"] if r % 2 == 0 else ["openmp", "tbb"]):
            args = [f"{a.bench_dir}/{cmd[0]}"] + cmd[1:] + ["--fleet-backend", backend]
            out = subprocess.run(args, capture_output=True, text=True, check=True).stdout
            for key, ms in parse(out):
                cells[backend][key].append(ms)
    if not cells["tbb"] or cells["tbb"].keys() != cells["openmp"].keys():
        sys.exit(f"backend_parity: {name}: the two backends' runs gave different cells")
    rows = sorted((statistics.median(cells["openmp"][k]) / statistics.median(cells["tbb"][k]),
                   k, statistics.median(cells["tbb"][k]), statistics.median(cells["openmp"][k]))
                  for k in cells["tbb"])
    print(f"## {name}: {' '.join(cmd)} --fleet-backend tbb|openmp, {a.runs} runs each, medians")
    print("| cell | TBB ms | OpenMP ms | OpenMP / TBB |\n|---|---|---|---|")
    for ratio, key, t, o in rows:
        print(f"| {key} | {t:.3f} | {o:.3f} | {ratio:.3f} |")
    print(f"{len(rows)} cells, OpenMP / TBB from {rows[0][0]:.3f} to {rows[-1][0]:.3f}\n")
    sys.stdout.flush()
    worst = max(worst, rows[-1][0])
print(f"worst cell: OpenMP / TBB {worst:.3f}")
