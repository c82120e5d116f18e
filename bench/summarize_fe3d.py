#!/usr/bin/env python3
"""Turns bench_fe3d_vs_vtk's CSV into the compact Markdown table of docs/performance.md.

    python3 bench/summarize_fe3d.py results.csv > table.md

One row per volume and thread count; for each of normals off / on and buffers reused / fresh,
the medians of Fleet and vtkFlyingEdges3D in ms and their ratio. The lowest ratio is marked.
"""
import csv
import sys


def main(path):
    rows = list(csv.DictReader(open(path)))
    keys = []
    table = {}
    for r in rows:
        k = (r["volume"], int(r["threads"]))
        if k not in table:
            keys.append(k)
            table[k] = {"triangles": int(r["triangles"])}
        table[k][(r["normals"], r["buffers"])] = (
            float(r["fleet_median_ms"]), float(r["vtk_median_ms"]), float(r["speedup"]))
    worst = min(float(r["speedup"]) for r in rows)
    cols = [("off", "reused"), ("off", "fresh"), ("on", "reused"), ("on", "fresh")]
    print("| volume | threads | triangles | " +
          " | ".join(f"normals {n}, {b}: Fleet / VTK ms (x)" for n, b in cols) + " |")
    print("|---|---|---|" + "---|" * len(cols))
    for k in keys:
        cells = []
        for c in cols:
            f, v, x = table[k][c]
            mark = "**" if x == worst else ""
            cells.append(f"{f:.1f} / {v:.1f} ({mark}{x:.2f}x{mark})")
        print(f"| {k[0]} | {k[1]} | {table[k]['triangles']:,} | " + " | ".join(cells) + " |")


if __name__ == "__main__":
    if len(sys.argv) != 2:
        sys.exit("usage: summarize_fe3d.py results.csv")
    main(sys.argv[1])
