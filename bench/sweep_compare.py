#!/usr/bin/env python3
"""Runs bench_compare_methods over volume sizes and thread counts and draws the plots of the
performance page (docs/performance.md) with gnuplot (Debian's gnuplot-nox, PNG terminal).

    python3 bench/sweep_compare.py [--bin build/release/bench/bench_compare_methods]
        [--field tangle] [--sizes 64,128,192,256,320] [--threads 1,2] [--reps 3] [--out DIR]

Writes DIR/sweep.csv (every method at every size and thread count: median and minimum ms,
triangles, Mtri/s, ratio to vtkFlyingEdges3D), DIR/sweep.md (a table at the largest size),
DIR/time_vs_size.png (median ms against voxels, per method, log-log, at the largest thread
count) and DIR/speedup_vs_threads.png (each method's median at 1 thread over its median at T
threads, at the largest size). Each driver run is one process: all methods on the same volume at
the same thread count, interleaved.
"""
import argparse
import csv
import os
import subprocess
import sys
import tempfile


def run_driver(binary, field, size, threads, reps):
    with tempfile.NamedTemporaryFile(suffix=".csv", delete=False) as f:
        path = f.name
    try:
        subprocess.run([binary, "--field", field, "--size", str(size), "--threads", str(threads),
                        "--reps", str(reps), "--csv", path], check=True,
                       stdout=subprocess.DEVNULL)
        return list(csv.DictReader(open(path)))
    finally:
        os.unlink(path)


def gnuplot(script):
    subprocess.run(["gnuplot"], input=script.encode(), check=True)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--bin", default="build/release/bench/bench_compare_methods")
    ap.add_argument("--field", default="tangle")
    ap.add_argument("--sizes", default="64,128,192,256,320")
    ap.add_argument("--threads", default="1,2")
    ap.add_argument("--reps", type=int, default=3)
    ap.add_argument("--out", default="bench-results")
    a = ap.parse_args()
    sizes = [int(s) for s in a.sizes.split(",")]
    threads = [int(t) for t in a.threads.split(",")]
    os.makedirs(a.out, exist_ok=True)

    rows = []
    for t in threads:
        for n in sizes:
            print(f"sweep: {a.field} {n}^3, {t} thread(s)", file=sys.stderr, flush=True)
            for r in run_driver(a.bin, a.field, n, t, a.reps):
                r.update(size=n, threads=t, voxels=n ** 3)
                rows.append(r)
    fields = ["size", "voxels", "threads", "method", "median_ms", "min_ms", "triangles",
              "mtri_per_s", "ratio_to_vtkFlyingEdges3D"]
    with open(os.path.join(a.out, "sweep.csv"), "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=fields, extrasaction="ignore")
        w.writeheader()
        w.writerows(rows)

    methods = []
    for r in rows:
        if r["method"] not in methods:
            methods.append(r["method"])
    # Floors are not methods: they go in the table, not in the plots.
    plotted = [m for m in methods if "floor" not in m]
    tmax, nmax = max(threads), max(sizes)

    def med(m, n, t):
        for r in rows:
            if r["method"] == m and r["size"] == n and r["threads"] == t:
                return float(r["median_ms"])
        return None

    data = os.path.join(a.out, "time_vs_size.dat")
    with open(data, "w") as f:
        for m in plotted:
            f.write(f'"{m}"\n')
            for n in sizes:
                f.write(f"{n ** 3} {med(m, n, tmax)}\n")
            f.write("\n\n")
    gnuplot(f"""
set terminal pngcairo size 1100,700 noenhanced
set output '{os.path.join(a.out, "time_vs_size.png")}'
set title '{a.field}: median time against volume size, {tmax} thread(s)'
set logscale xy
set xlabel 'voxels'
set ylabel 'ms (median)'
set key outside right
set grid
plot for [i=0:{len(plotted) - 1}] '{data}' index i using 1:2 with linespoints title columnheader(1)
""")
    data2 = os.path.join(a.out, "speedup_vs_threads.dat")
    with open(data2, "w") as f:
        for m in plotted:
            f.write(f'"{m}"\n')
            for t in threads:
                base, cur = med(m, nmax, min(threads)), med(m, nmax, t)
                f.write(f"{t} {base / cur if base and cur else 'NaN'}\n")
            f.write("\n\n")
    gnuplot(f"""
set terminal pngcairo size 1100,700 noenhanced
set output '{os.path.join(a.out, "speedup_vs_threads.png")}'
set title '{a.field} {nmax}^3: speed-up against threads (median at {min(threads)} thread / median at T)'
set xlabel 'threads'
set ylabel 'speed-up'
set xtics 1
set key outside right
set grid
plot for [i=0:{len(plotted) - 1}] '{data2}' index i using 1:2 with linespoints title columnheader(1)
""")
    with open(os.path.join(a.out, "sweep.md"), "w") as f:
        f.write(f"| method | " + " | ".join(f"{t} thread(s): ms (x vs vtkFlyingEdges3D)" for t in threads) + " |\n")
        f.write("|---|" + "---|" * len(threads) + "\n")
        for m in methods:
            cells = []
            for t in threads:
                r = next(r for r in rows if r["method"] == m and r["size"] == nmax and r["threads"] == t)
                cells.append(f"{float(r['median_ms']):.1f} ({float(r['ratio_to_vtkFlyingEdges3D']):.2f}x)")
            f.write(f"| {m} | " + " | ".join(cells) + " |\n")
    print(f"sweep: wrote {a.out}/sweep.csv, sweep.md, time_vs_size.png, speedup_vs_threads.png",
          file=sys.stderr)


if __name__ == "__main__":
    main()
