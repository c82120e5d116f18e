"""A Python VTK pipeline with Fleet's filter where vtkFlyingEdges3D stood.

Run by ctest with PYTHONPATH pointing at the build's python/ folder. Checks the wrapped class
against vtkFlyingEdges3D on the same sources: the same triangles and points (counts, bounds,
area, enclosed volume), the same arrays, and that the wrapped filter keeps VTK's and Fleet's API.
"""
import sys

from vtkmodules.vtkCommonCore import vtkCommand
from vtkmodules.vtkFiltersCore import vtkFlyingEdges3D
from vtkmodules.vtkFiltersCore import vtkMassProperties
from vtkmodules.vtkImagingCore import vtkRTAnalyticSource

import fleet
from fleet import vtkFleetFlyingEdges3D

failures = []


def check(cond, what):
    if not cond:
        failures.append(what)
        print("FAIL:", what)


def contour(cls, source, values, normals=True, **config):
    f = cls()
    f.SetInputConnection(source.GetOutputPort())
    for n, v in enumerate(values):
        f.SetValue(n, v)
    f.SetComputeNormals(normals)
    f.ComputeScalarsOn()
    for name, value in config.items():
        getattr(f, "Set" + name)(value)
    f.Update()
    return f, f.GetOutput()


def mass(pd):
    m = vtkMassProperties()
    m.SetInputData(pd)
    m.Update()
    return m.GetSurfaceArea(), m.GetVolume()


def same_surface(a, b, what):
    check(a.GetNumberOfPolys() == b.GetNumberOfPolys() > 0,
          f"{what}: triangles {a.GetNumberOfPolys()} vs {b.GetNumberOfPolys()}")
    check(a.GetNumberOfPoints() == b.GetNumberOfPoints(),
          f"{what}: points {a.GetNumberOfPoints()} vs {b.GetNumberOfPoints()}")
    ba, bb = a.GetBounds(), b.GetBounds()
    check(all(abs(x - y) < 1e-4 for x, y in zip(ba, bb)), f"{what}: bounds {ba} vs {bb}")
    (aa, va), (ab, vb) = mass(a), mass(b)
    check(abs(aa - ab) <= 1e-5 * ab, f"{what}: area {aa} vs {ab}")
    check(abs(va - vb) <= 1e-4 * abs(vb), f"{what}: volume {va} vs {vb}")


src = vtkRTAnalyticSource()
src.SetWholeExtent(-24, 24, -20, 20, -16, 16)

ref_filter, ref = contour(vtkFlyingEdges3D, src, [150.0])
ours_filter, ours = contour(vtkFleetFlyingEdges3D, src, [150.0])
check(isinstance(ours_filter, vtkFlyingEdges3D), "vtkFleetFlyingEdges3D is a vtkFlyingEdges3D")
check(ours_filter.GetClassName() == "vtkFleetFlyingEdges3D", "class name")
same_surface(ours, ref, "wavelet at 150")
for name in ("Normals", "RTData"):
    check(ours.GetPointData().GetArray(name) is not None, f"output array {name}")
    check(ref.GetPointData().GetArray(name) is not None, f"reference array {name}")
n_ours, n_ref = ours.GetPointData().GetArray("Normals"), ref.GetPointData().GetArray("Normals")
check(n_ours.GetNumberOfTuples() == n_ref.GetNumberOfTuples(), "normal count")

# Several values, Fleet's own settings, re-execution with a new value.
_, ref3 = contour(vtkFlyingEdges3D, src, [100.0, 150.0, 200.0], normals=False)
f3, ours3 = contour(vtkFleetFlyingEdges3D, src, [100.0, 150.0, 200.0], normals=False,
                    Backend="sequential", NumberOfThreads=2)
same_surface(ours3, ref3, "three values, sequential backend")
check(f3.GetBackend() == "sequential", "GetBackend")
check(f3.GetNumberOfThreads() == 2, "GetNumberOfThreads")
f3.SetValue(0, 180.0)
f3.SetNumberOfContours(1)
f3.Update()
_, ref180 = contour(vtkFlyingEdges3D, src, [180.0], normals=False)
same_surface(f3.GetOutput(), ref180, "re-executed at 180")
check(f3.GetLastExecutionTime() >= 0.0, "GetLastExecutionTime")

# Progress events reach Python observers.
seen = []
f4 = vtkFleetFlyingEdges3D()
f4.SetInputConnection(src.GetOutputPort())
f4.SetValue(0, 150.0)
f4.AddObserver(vtkCommand.ProgressEvent, lambda obj, ev: seen.append(obj.GetProgress()))
f4.Update()
check(len(seen) > 0 and max(seen) == 1.0, f"progress events {seen[:5]}")

print("fleet", fleet.__version__, "-", "ok" if not failures else f"{len(failures)} failure(s)")
sys.exit(1 if failures else 0)
