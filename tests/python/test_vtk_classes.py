"""Every public VTK class of Fleet from Python, with its Fleet methods.

Run by ctest with PYTHONPATH pointing at the build's python/ folder (and by the package test on
an installed tree). vtkFleetFlyingEdges2D against vtkFlyingEdges2D on the same image,
vtkFleetFlyingEdges3D's low-resolution settings against vtkExtractVOI + vtkFlyingEdges3D,
vtkFleetDiscreteFlyingEdges3D and 2D against vtkDiscreteFlyingEdges3D and 2D on the same label
map, and vtkFleetLowResInteraction driven by VTK interaction events sent from Python.
"""
import sys

from vtkmodules.vtkCommonCore import vtkCommand, vtkObject
from vtkmodules.vtkCommonCore import vtkFloatArray, vtkUnsignedShortArray
from vtkmodules.vtkCommonDataModel import vtkImageData, vtkStaticPointLocator
from vtkmodules.vtkFiltersCore import vtkFlyingEdges2D, vtkFlyingEdges3D
from vtkmodules.vtkFiltersGeneral import vtkDiscreteFlyingEdges2D, vtkDiscreteFlyingEdges3D
from vtkmodules.vtkImagingCore import vtkExtractVOI, vtkRTAnalyticSource

import fleet
from fleet import (vtkFleetDiscreteFlyingEdges2D, vtkFleetDiscreteFlyingEdges3D,
                   vtkFleetFlyingEdges2D, vtkFleetFlyingEdges3D, vtkFleetLowResInteraction)

failures = []


def check(cond, what):
    if not cond:
        failures.append(what)
        print("FAIL:", what)


def same_points(a, b, tol=1e-4):
    """Equal point counts, and every point of each within tol of a point of the other (the
    order of the points is not VTK's contract)."""
    if a.GetNumberOfPoints() != b.GetNumberOfPoints() or a.GetNumberOfPoints() == 0:
        return False
    for x, y in ((a, b), (b, a)):
        locator = vtkStaticPointLocator()
        locator.SetDataSet(y)
        locator.BuildLocator()
        for i in range(x.GetNumberOfPoints()):
            p = x.GetPoint(i)
            q = y.GetPoint(locator.FindClosestPoint(p))
            if max(abs(u - v) for u, v in zip(p, q)) > tol:
                return False
    return True


def run(f, port, value, **config):
    f.SetInputConnection(port)
    f.SetValue(0, value)
    for name, v in config.items():
        getattr(f, "Set" + name)(*(v if isinstance(v, tuple) else (v,)))
    f.Update()
    return f.GetOutput()


# --- vtkFleetFlyingEdges2D ------------------------------------------------------------------
image = vtkRTAnalyticSource()
image.SetWholeExtent(-30, 30, -24, 24, 0, 0)
ours2 = vtkFleetFlyingEdges2D()
check(isinstance(ours2, vtkFlyingEdges2D), "vtkFleetFlyingEdges2D is a vtkFlyingEdges2D")
check(ours2.GetClassName() == "vtkFleetFlyingEdges2D", "2D class name")
a = run(ours2, image.GetOutputPort(), 160.0, Backend="sequential", NumberOfThreads=2,
        ReuseBuffers=False, ComputeScalars=True)
b = run(vtkFlyingEdges2D(), image.GetOutputPort(), 160.0, ComputeScalars=True)
check(a.GetNumberOfLines() == b.GetNumberOfLines() > 0,
      f"2D lines {a.GetNumberOfLines()} vs {b.GetNumberOfLines()}")
check(same_points(a, b), "2D points equal vtkFlyingEdges2D's")
check(a.GetPointData().GetScalars().GetName() == "RTData", "2D scalars keep the input's name")
check((ours2.GetBackend(), ours2.GetNumberOfThreads(), ours2.GetReuseBuffers()) ==
      ("sequential", 2, False), "2D Fleet settings read back")
ours2.ReuseBuffersOn()
check(ours2.GetReuseBuffers(), "ReuseBuffersOn")
check(ours2.GetLastExecutionTime() >= 0.0, "2D GetLastExecutionTime")

# --- vtkFleetFlyingEdges3D's Fleet methods ---------------------------------------------------
volume = vtkRTAnalyticSource()
volume.SetWholeExtent(-24, 24, -20, 20, -16, 16)
f3 = vtkFleetFlyingEdges3D()
low = run(f3, volume.GetOutputPort(), 150.0, SampleRate=(2, 2, 2), ComputeNormals=False)
voi = vtkExtractVOI()
voi.SetInputConnection(volume.GetOutputPort())
voi.SetVOI(-24, 24, -20, 20, -16, 16)
voi.SetSampleRate(2, 2, 2)
ref = run(vtkFlyingEdges3D(), voi.GetOutputPort(), 150.0, ComputeNormals=False)
check(low.GetNumberOfPolys() == ref.GetNumberOfPolys() > 0,
      f"sample rate 2: {low.GetNumberOfPolys()} vs {ref.GetNumberOfPolys()} triangles")
check(same_points(low, ref), "sample rate 2: the points of vtkExtractVOI + vtkFlyingEdges3D")
check(f3.GetSampleRate() == (2, 2, 2), f"GetSampleRate {f3.GetSampleRate()}")
f3.SetSampleRate(3)
check(f3.GetSampleRate() == (3, 3, 3), "SetSampleRate(k)")
f3.SetSampleModeToAveraged()
check(f3.GetSampleMode() == 1, "SetSampleModeToAveraged")
f3.Update()
check(f3.GetOutput().GetNumberOfPolys() > 0, "averaged level gives a surface")
f3.SetSampleModeToStrided()
f3.SetSampleRate(1)
for _ in range(3):  # the row metadata is built on the second execution, used from the third
    f3.Update()
    f3.Modified()
check(f3.GetLastRowsSkipped() >= 0, "GetLastRowsSkipped")
vtkObject.GlobalWarningDisplayOff()  # the error below is expected
f3.SetBackend("no-such-backend")  # reported with vtkErrorMacro, setting unchanged
vtkObject.GlobalWarningDisplayOn()
check(f3.GetBackend() == "", f"an unknown backend leaves the setting: {f3.GetBackend()!r}")

# --- vtkFleetDiscreteFlyingEdges3D and 2D -----------------------------------------------------
def label_map(nx, ny, nz):
    """Boxes of 7 samples a side holding labels 1..5, and a "weight" array beside them."""
    img = vtkImageData()
    img.SetDimensions(nx, ny, nz)
    img.SetSpacing(0.5, 1.0, 1.5)
    labels = vtkUnsignedShortArray()
    labels.SetName("labels")
    weight = vtkFloatArray()
    weight.SetName("weight")
    for a in (labels, weight):
        a.SetNumberOfTuples(nx * ny * nz)
    for k in range(nz):
        for j in range(ny):
            for i in range(nx):
                n = i + nx * (j + ny * k)
                labels.SetValue(n, (i // 7 + 3 * (j // 7) + 2 * (k // 7)) % 5 + 1)
                weight.SetValue(n, float(n % 17))
    img.GetPointData().SetScalars(labels)
    img.GetPointData().AddArray(weight)
    return img


def discrete_pair(fleet_class, vtk_class, img, cells):
    """Fleet's discrete filter and VTK's, labels 1..5 of img, both run; Fleet's checked against
    VTK's (its class, the cell count given by cells(polydata), the points)."""
    ours, ref = fleet_class(), vtk_class()
    check(isinstance(ours, vtk_class), f"a {vtk_class.__name__}")
    for f in (ours, ref):
        f.SetInputData(img)
        f.GenerateValues(5, 1, 5)
        f.Update()
    a, b = ours.GetOutput(), ref.GetOutput()
    check(cells(a) == cells(b) and cells(b) > 0,
          f"{fleet_class.__name__}: {cells(a)} cells against VTK's {cells(b)}")
    check(same_points(a, b), f"{fleet_class.__name__}: the points are VTK's")
    return ours, cells(a)


ours_d3, per_label_triangles = discrete_pair(
    vtkFleetDiscreteFlyingEdges3D, vtkDiscreteFlyingEdges3D, label_map(23, 19, 16),
    lambda pd: pd.GetNumberOfPolys())
ours_d3.SetNumberOfThreads(2)
ours_d3.SetBackend("sequential")
check(ours_d3.GetNumberOfThreads() == 2 and ours_d3.GetBackend() == "sequential",
      "discrete 3D Fleet settings")
ours_d3.InterpolateAttributesOn()
ours_d3.Update()
w = ours_d3.GetOutput().GetPointData().GetArray("weight")
check(w is not None and w.GetNumberOfTuples() == ours_d3.GetOutput().GetNumberOfPoints(),
      "InterpolateAttributes gives every point a weight")
ours_d3.InterpolateAttributesOff()
ours_d3.SharedBoundariesOn()
ours_d3.Update()
pairs = ours_d3.GetOutput().GetCellData().GetArray(0)
check(pairs is not None and pairs.GetNumberOfComponents() == 2
      and 0 < ours_d3.GetOutput().GetNumberOfPolys() < per_label_triangles,
      "SharedBoundaries: each face once, with its label pair")
discrete_pair(vtkFleetDiscreteFlyingEdges2D, vtkDiscreteFlyingEdges2D, label_map(41, 37, 1),
              lambda pd: pd.GetNumberOfLines())

# --- vtkFleetLowResInteraction ---------------------------------------------------------------
helper = vtkFleetLowResInteraction()
helper.SetFilter(f3)
check(helper.GetFilter() is f3, "GetFilter")
helper.SetInteractiveSampleRate(4)
helper.SetStillSampleRate(1)
widget = vtkObject()  # any object that sends the interaction events
helper.Observe(widget)
widget.InvokeEvent(vtkCommand.StartInteractionEvent)
check(helper.GetInteracting() and f3.GetSampleRate() == (4, 4, 4),
      f"StartInteractionEvent: rate {f3.GetSampleRate()}")
widget.InvokeEvent(vtkCommand.EndInteractionEvent)
check(not helper.GetInteracting() and f3.GetSampleRate() == (1, 1, 1),
      f"EndInteractionEvent: rate {f3.GetSampleRate()}")
helper.SetFrameBudget(1e-9)  # nothing fits: the factor doubles after each interactive execution
helper.SetMaximumSampleRate(8)
helper.StartInteraction()
f3.Update()
check(helper.GetInteractiveSampleRate() == 8, f"frame budget: {helper.GetInteractiveSampleRate()}")
helper.StopObserving()
helper.EndInteraction()

print("fleet", fleet.__version__, "from", fleet.__file__, "-",
      "ok" if not failures else f"{len(failures)} failure(s)")
sys.exit(1 if failures else 0)
