#!/usr/bin/python3
"""fleet.marching_cubes and fleet.contour against scikit-image and VTK, in one process.

On the same arrays (sphere, gyroid, tangle, wavelet at N^3 float32; an int16 CT-like volume; the
MRI volume of insighttoolkit5-examples when installed), at 1 and 2 threads: scikit-image's
marching_cubes (Lewiner, the default, and Lorensen; one thread), vtkFlyingEdges3D through
numpy_to_vtk (VTK's STDThread backend), fleet.marching_cubes, fleet.contour, and Fleet's C++ core
(the core's own wall time of the same fleet.contour call, contour_stats.seconds_total).
Median wall time of --reps runs (scikit-image: --sk-reps) and the peak memory of one more run
(growth of the process's peak RSS over its RSS before the call, /proc/self/status VmHWM after
resetting it; Fleet's block cache emptied first), next to the output's bytes.

    PYTHONPATH=build/release/python /usr/bin/python3 bench/bench_python.py --size 256 --reps 3
"""
import argparse
import gc
import os
import platform
import statistics
import sys
import time

import numpy as np

import fleet


def fields(n):
    ax = np.linspace(-1.0, 1.0, n, dtype=np.float32)
    z, y, x = ax[:, None, None], ax[None, :, None], ax[None, None, :]
    yield "sphere", lambda: np.sqrt(x * x + y * y + z * z), 0.5
    s = np.float32(4 * np.pi)
    yield "gyroid", lambda: (np.sin(s * x) * np.cos(s * y) + np.sin(s * y) * np.cos(s * z)
                             + np.sin(s * z) * np.cos(s * x)), 0.0
    t = np.float32(3.0)
    yield "tangle", lambda: ((t * x) ** 4 - 5 * (t * x) ** 2 + (t * y) ** 4 - 5 * (t * y) ** 2
                             + (t * z) ** 4 - 5 * (t * z) ** 2 + np.float32(11.8)), 0.0
    # vtkRTAnalyticSource's formula over [-10, 10]^3 (its default extent, resampled to n).
    w = ax * np.float32(10)
    wx, wy, wz = w[None, None, :], w[None, :, None], w[:, None, None]
    yield "wavelet", lambda: (255 * np.exp(-(wx * wx + wy * wy + wz * wz) / 200)
                              + 10 * np.sin(60 * wx / 10) + 18 * np.sin(30 * wy / 10)
                              + 5 * np.cos(40 * wz / 10)).astype(np.float32), 150.0

    def ct():
        rng = np.random.default_rng(1)
        r = np.sqrt(x * x + y * y + z * z)
        v = np.where(r < 0.8, 40, -1000).astype(np.int16)
        v[(r > 0.6) & (r < 0.7)] = 1000
        v += rng.integers(-30, 30, size=v.shape, dtype=np.int16)
        return v
    yield "ct-int16", ct, 300.5


def mri():
    try:
        import nibabel
    except ImportError:
        return None
    path = os.environ.get("FLEET_MRI_VOLUME",
                          "/usr/share/doc/insighttoolkit5-examples/examples/Data/"
                          "KmeansTest_T1UCharRaw.nii.gz")
    if not os.path.isfile(path):
        return None
    return np.asanyarray(nibabel.load(path).dataobj), 80.5


def rss_kib(field):
    with open("/proc/self/status") as f:
        for line in f:
            if line.startswith(field + ":"):
                return int(line.split()[1])
    return 0


def peak_mib(call):
    """MiB the process's peak RSS rose above its RSS before @p call."""
    fleet.release_memory()
    gc.collect()
    try:
        with open("/proc/self/clear_refs", "w") as f:
            f.write("5")  # resets VmHWM to the current RSS
    except OSError:
        return float("nan")
    before = rss_kib("VmRSS")
    result = call()
    peak = rss_kib("VmHWM")
    del result
    return (peak - before) / 1024


def timed(call, reps):
    times = []
    for _ in range(reps):
        t0 = time.perf_counter()
        out = call()
        times.append(time.perf_counter() - t0)
        del out
    return statistics.median(times)


def vtk_runner(volume, level):
    from vtkmodules.util import numpy_support
    from vtkmodules.vtkCommonDataModel import vtkImageData
    from vtkmodules.vtkFiltersCore import vtkFlyingEdges3D

    def run():
        img = vtkImageData()
        img.SetDimensions(*volume.shape[::-1])
        img.GetPointData().SetScalars(numpy_support.numpy_to_vtk(volume.ravel(), deep=False))
        f = vtkFlyingEdges3D()
        f.SetInputData(img)
        f.SetValue(0, level)
        f.ComputeNormalsOn()
        f.Update()
        return f.GetOutput()
    return run


def main():
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--size", type=int, default=256)
    p.add_argument("--reps", type=int, default=3)
    p.add_argument("--sk-reps", type=int, default=1)
    p.add_argument("--threads", default="1,2")
    p.add_argument("--no-skimage", action="store_true")
    p.add_argument("--no-vtk", action="store_true")
    p.add_argument("--only", default="", help="comma-separated volume names (prefixes) to run")
    args = p.parse_args()
    threads = [int(t) for t in args.threads.split(",")]

    try:
        from skimage.measure import marching_cubes as sk_mc
    except ImportError:
        sk_mc = None
    if args.no_skimage:
        sk_mc = None
    vtk_smp = None
    if not args.no_vtk:
        try:
            from vtkmodules.vtkCommonCore import vtkSMPTools
            vtk_smp = vtkSMPTools
            vtk_smp.SetBackend("STDThread")
        except ImportError:
            pass

    print(f"# {time.strftime('%Y-%m-%d %H:%M')}  {platform.node()}  {platform.processor() or platform.machine()}"
          f"  cores={os.cpu_count()}  fleet {fleet.__version__} ({fleet._fleet.instruction_set()})"
          f"  numpy {np.__version__}  python {platform.python_version()}")
    print(f"# {' '.join(sys.argv)}")
    head = ("volume", "triangles", "threads", "skimage lewiner", "skimage lorensen", "vtkFE3D",
            "fleet.mc", "fleet.contour", "core", "contour/core", "lewiner/contour", "lewiner/mc",
            "peak MiB (contour)", "output MiB")
    print("| " + " | ".join(head) + " |")
    print("|" + "---|" * len(head))

    cases = list(fields(args.size))
    m = mri()
    if m is not None:
        cases.append(("mri-" + "x".join(map(str, m[0].shape)), lambda: m[0], m[1]))
    only = [o for o in args.only.split(",") if o]
    for name, make, level in cases:
        if only and not any(name.startswith(o) for o in only):
            continue
        volume = np.ascontiguousarray(make())
        sk = {}
        if sk_mc is not None:
            sk["lewiner"] = timed(lambda: sk_mc(volume, level), args.sk_reps)
            sk["lorensen"] = timed(lambda: sk_mc(volume, level, method="lorensen"), args.sk_reps)
        for n in threads:
            vtk_t = float("nan")
            if vtk_smp is not None:
                vtk_smp.Initialize(n)
                vtk_t = timed(vtk_runner(volume, level), args.reps)
            cores = []

            def contour():
                mesh = fleet.contour(volume, level, threads=n)
                cores.append(mesh.stats["seconds_total"])
                return mesh
            contour()  # warm: scratch memory and output pages
            cores.clear()
            c_t = timed(contour, args.reps)
            core_t = statistics.median(cores)
            mc_t = float("nan")
            if n == max(threads):
                # After fleet.contour's runs, which also let VTK's worker threads go quiet.
                fleet.marching_cubes(volume, level)  # warm, as for contour
                mc_t = timed(lambda: fleet.marching_cubes(volume, level), args.reps)
            mesh = contour()
            out_mib = sum(a.nbytes for a in (mesh.points, mesh.triangles, mesh.normals)) / 2 ** 20
            tris = len(mesh.triangles)
            del mesh
            peak = peak_mib(lambda: fleet.contour(volume, level, threads=n))
            ms = lambda t: f"{t * 1e3:.1f}" if t == t else "-"
            ratio = lambda a, b: f"{a / b:.1f}x" if a == a and b == b else "-"
            lew = sk.get("lewiner", float("nan"))
            print(f"| {name} | {tris} | {n} | {ms(lew)} | {ms(sk.get('lorensen', float('nan')))} | "
                  f"{ms(vtk_t)} | {ms(mc_t)} | {ms(c_t)} | {ms(core_t)} | {c_t / core_t:.2f} | "
                  f"{lew / c_t:.1f}x | {ratio(lew, mc_t)} | {peak:.1f} | {out_mib:.1f} |", flush=True)
        del volume


if __name__ == "__main__":
    main()
