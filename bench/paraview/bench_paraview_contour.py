"""ParaView's Contour against Fleet's plugin filter, inside ParaView (pvpython): the speed a
ParaView user gets when dragging the isovalue.

For each Wavelet size (centred on the origin, as ParaView's default Wavelet), the source is updated once (cached), then each filter re-executes on
alternating contour values; the time of UpdatePipeline() is taken per re-execution and the
median reported, at ParaView's default thread count and at the thread counts asked for.

usage: pvpython bench_paraview_contour.py PARAVIEW_PYTHONPATH PLUGIN [--sizes 256,512]
       [--threads 1,2] [--repeats 7] [--json FILE]
"""
import argparse
import json
import statistics
import sys
import time

sys.path.insert(0, sys.argv[1])  # python3-paraview's package first, before Debian's VTK 9.1

from paraview import servermanager as sm  # noqa: E402
from paraview import simple as pv  # noqa: E402
from vtkmodules.vtkCommonCore import vtkSMPTools  # noqa: E402

parser = argparse.ArgumentParser()
parser.add_argument("paraview_pythonpath")
parser.add_argument("plugin")
parser.add_argument("--sizes", default="256,512")
parser.add_argument("--threads", default="1,2")
parser.add_argument("--repeats", type=int, default=7)
parser.add_argument("--json")
args = parser.parse_args()

pv.LoadPlugin(args.plugin, remote=False, ns=vars(pv))
default_threads = vtkSMPTools.GetEstimatedNumberOfThreads()
print(f"ParaView {sm.vtkSMProxyManager.GetParaViewSourceVersion()}, VTK SMP backend "
      f"{vtkSMPTools.GetBackend()}, default threads {default_threads}")


def median_update(proxy, values):
    times = []
    for i in range(args.repeats + 1):
        proxy.Isosurfaces = [values[i % 2]]
        start = time.perf_counter()
        proxy.UpdatePipeline()
        elapsed = time.perf_counter() - start
        if i:  # the first execution allocates; the user drags a slider after it
            times.append(elapsed)
    return statistics.median(times), proxy.GetDataInformation().GetNumberOfCells()


rows = []
for n in (int(s) for s in args.sizes.split(",")):
    # Centred as ParaView's default Wavelet is, at the middle of its range (the value ParaView's
    # Contour starts from), then 1% of the range above it.
    h = n // 2
    source = pv.Wavelet(WholeExtent=[-h, n - 1 - h] * 3)
    source.UpdatePipeline()
    lo, hi = source.PointData["RTData"].GetRange()
    values = (0.5 * (lo + hi), 0.5 * (lo + hi) + 0.01 * (hi - lo))
    for threads in ["default"] + [int(t) for t in args.threads.split(",")]:
        # "default": each as it comes (ParaView's SMP default; Fleet's 0, every core).
        count = default_threads if threads == "default" else threads
        vtkSMPTools.Initialize(count)
        kw = dict(Input=source, ContourBy=["POINTS", "RTData"], ComputeNormals=1,
                  ComputeScalars=1)
        contour = pv.Contour(**kw)
        fleet = pv.FleetIsosurface(NumberOfThreads=0 if threads == "default" else count, **kw)
        t_pv, cells_pv = median_update(contour, values)
        t_fleet, cells_fleet = median_update(fleet, values)
        row = dict(size=n, threads=threads, paraview_threads=vtkSMPTools.GetEstimatedNumberOfThreads(),
                   paraview_ms=1e3 * t_pv,
                   fleet_ms=1e3 * t_fleet, ratio=t_pv / t_fleet, triangles=cells_fleet,
                   same_triangle_count=cells_pv == cells_fleet)
        rows.append(row)
        print(f"{n}^3 threads={threads} (ParaView's SMP: {row['paraview_threads']}): "
              f"ParaView Contour {1e3 * t_pv:.1f} ms, "
              f"Fleet Isosurface {1e3 * t_fleet:.1f} ms, {t_pv / t_fleet:.1f}x "
              f"({cells_fleet} triangles, same count: {cells_pv == cells_fleet})", flush=True)
        pv.Delete(fleet)
        pv.Delete(contour)
    pv.Delete(source)

if args.json:
    with open(args.json, "w") as out:
        json.dump(rows, out, indent=1)
