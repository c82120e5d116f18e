"""vtkFleetFlyingEdgesPlaneCutter from Python: in a pipeline in place of
vtkFlyingEdgesPlaneCutter (same triangle and point counts, same point set), a vtkFlyingEdgesPlaneCutter
itself, its Fleet methods (backend, threads, sample rate against vtkExtractVOI + VTK's cutter).

Run by ctest with PYTHONPATH pointing at the build's python/ folder. Prints "- ok" on success.
"""
import sys

from vtkmodules.vtkCommonDataModel import vtkPlane, vtkStaticPointLocator
from vtkmodules.vtkFiltersCore import vtkFlyingEdgesPlaneCutter
from vtkmodules.vtkImagingCore import vtkExtractVOI, vtkRTAnalyticSource

from fleet import vtkFleetFlyingEdgesPlaneCutter

failures = []


def check(cond, what):
    if not cond:
        failures.append(what)
        print("FAIL:", what)


def same_points(a, b, tol=1e-4):
    if a.GetNumberOfPoints() != b.GetNumberOfPoints() or a.GetNumberOfPoints() == 0:
        return False
    loc = vtkStaticPointLocator()
    loc.SetDataSet(b)
    loc.BuildLocator()
    for i in range(a.GetNumberOfPoints()):
        p = a.GetPoint(i)
        q = b.GetPoint(loc.FindClosestPoint(p))
        if max(abs(p[k] - q[k]) for k in range(3)) > tol:
            return False
    return True


src = vtkRTAnalyticSource()
src.SetWholeExtent(-24, 24, -20, 22, -18, 18)
plane = vtkPlane()
plane.SetOrigin(0.4, -1.3, 2.2)
plane.SetNormal(0.36, 0.48, 0.8)

fleet_cut = vtkFleetFlyingEdgesPlaneCutter()
check(fleet_cut.IsA("vtkFlyingEdgesPlaneCutter"), "is a vtkFlyingEdgesPlaneCutter")
fleet_cut.SetInputConnection(src.GetOutputPort())
fleet_cut.SetPlane(plane)
fleet_cut.SetBackend("sequential")
fleet_cut.SetNumberOfThreads(2)
ref = vtkFlyingEdgesPlaneCutter()
ref.SetInputConnection(src.GetOutputPort())
ref.SetPlane(plane)
fleet_cut.Update()
ref.Update()
a, b = fleet_cut.GetOutput(), ref.GetOutput()
check(a.GetNumberOfCells() == b.GetNumberOfCells() > 100, "same triangles as vtkFlyingEdgesPlaneCutter")
check(same_points(a, b), "same points as vtkFlyingEdgesPlaneCutter")
check(a.GetPointData().GetScalars().GetName() == b.GetPointData().GetScalars().GetName(), "scalars name")
check(fleet_cut.GetLastCutCells() > 0 and fleet_cut.GetBackend() == "sequential", "Fleet getters")

# The plane moves: the filter re-executes.
plane.SetOrigin(0.0, 0.0, -5.5)
fleet_cut.Update()
ref.Update()
check(fleet_cut.GetOutput().GetNumberOfCells() == ref.GetOutput().GetNumberOfCells(), "re-cut after the plane moved")

# A coarse cut: every 2nd sample, as vtkExtractVOI with sample rate 2 and VTK's cutter.
voi = vtkExtractVOI()
voi.SetInputConnection(src.GetOutputPort())
voi.SetVOI(-24, 24, -20, 22, -18, 18)
voi.SetSampleRate(2, 2, 2)
coarse_ref = vtkFlyingEdgesPlaneCutter()
coarse_ref.SetInputConnection(voi.GetOutputPort())
coarse_ref.SetPlane(plane)
coarse_ref.Update()
fleet_cut.SetSampleRate(2)
check(tuple(fleet_cut.GetSampleRate()) == (2, 2, 2), "GetSampleRate")
fleet_cut.Update()
check(fleet_cut.GetOutput().GetNumberOfCells() == coarse_ref.GetOutput().GetNumberOfCells() > 10,
      "SetSampleRate(2) as vtkExtractVOI + vtkFlyingEdgesPlaneCutter")
check(same_points(fleet_cut.GetOutput(), coarse_ref.GetOutput()), "coarse points")

if failures:
    sys.exit(1)
print("vtkFleetFlyingEdgesPlaneCutter - ok")
