#!/usr/bin/env python3
"""Times `fleet contour` phase by phase for every input and output format.

Generates one volume with `fleet gen`, writes it in each input format, then runs
`fleet contour --verbose` REPS times per input and per output format and prints the median of each
phase (read, contour, write) in ms, with the ratio to the baseline in the same run (.vti in,
.vtp out: VTK's own reader and writer).

usage: python3 scripts/bench_io.py [--fleet build/release/src/cli/fleet] [--size 256] [--reps 5]
"""
import argparse
import os
import re
import statistics
import subprocess
import tempfile

p = argparse.ArgumentParser()
p.add_argument("--fleet", default="build/release/src/cli/fleet")
p.add_argument("--field", default="gyroid")
p.add_argument("--size", type=int, default=256)
p.add_argument("--type", default="float32")
p.add_argument("--value", default="0")
p.add_argument("--reps", type=int, default=5)
p.add_argument("--threads", type=int, default=2)
a = p.parse_args()

PHASES = re.compile(r"read ([\d.]+) ms, range ([\d.]+) ms, contour ([\d.]+) ms .* write ([\d.]+) ms")


def run(args):
    r = subprocess.run([a.fleet] + args, capture_output=True, text=True, check=True)
    m = PHASES.search(r.stderr)
    if not m:
        raise SystemExit("no timings in: " + r.stderr)
    tri = re.search(r"-> (\d+) triangles", r.stdout)
    return [float(x) for x in m.groups()], int(tri.group(1)) if tri else 0


with tempfile.TemporaryDirectory() as d:
    inputs = {}
    for ext in ("vti", "mha", "nii", "nii.gz", "raw", "vdb"):
        path = os.path.join(d, "in." + ext)
        subprocess.run([a.fleet, "gen", a.field, "--size", str(a.size), "--type", a.type, "-o", path],
                       check=True, capture_output=True)
        inputs[ext] = path
    common = ["-v", a.value, "--normals", "--threads", str(a.threads), "--verbose"]
    print(f"{a.field} {a.size}^3 {a.type}, iso {a.value}, normals on, {a.threads} thread(s), "
          f"median of {a.reps}")
    print("input formats (output .ply):")
    base_read = None
    for ext, path in inputs.items():
        times = [run([ "contour", path, "-o", os.path.join(d, "o.ply")] + common)[0] for _ in range(a.reps)]
        read = statistics.median(t[0] for t in times)
        base_read = base_read or read
        print(f"  .{ext:<7} read {read:9.1f} ms  ({read / base_read:5.2f}x .vti)")
    print("output formats (input .vti):")
    base_write = None
    for ext in ("vtp", "ply", "stl", "obj", "vtk", "gltf"):
        out = os.path.join(d, "o." + ext)
        res = [run(["contour", inputs["vti"], "-o", out] + common) for _ in range(a.reps)]
        write = statistics.median(t[0][3] for t in res)
        contour = statistics.median(t[0][2] for t in res)
        base_write = base_write or write
        size = os.path.getsize(out) / 2**20
        print(f"  .{ext:<5} write {write:9.1f} ms  ({write / base_write:5.2f}x .vtp)  "
              f"{size:7.1f} MiB  contour {contour:7.1f} ms  {res[0][1]} triangles")
