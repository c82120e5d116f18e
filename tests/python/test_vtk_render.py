"""A rendered picture follows a re-executed Fleet filter (run under Xvfb by ctest).

The filters refill their output arrays in place when re-executed; the OpenGL mapper keeps the
buffers it uploaded for as long as the arrays' modification times say they are unchanged. This
renders a surface at one value, re-executes the same filter at another and renders again: the
second picture must be the one that a fresh filter at the second value gives, pixel for pixel,
and not the first. The colours come from the scalars' GetRange(), as a user's mapper would take
them. Exits 77 (skipped) without a display.
"""
import faulthandler
import os
import sys

# It has aborted (SIGABRT) a few times under a loaded ctest, between its two filters, with no
# message: the Python stack of the thread that aborts, for the next time.
faulthandler.enable()

from vtkmodules.vtkCommonCore import vtkObject
from vtkmodules.vtkFiltersCore import vtkFlyingEdges3D
from vtkmodules.vtkImagingCore import vtkRTAnalyticSource
from vtkmodules.vtkRenderingCore import (vtkActor, vtkPolyDataMapper, vtkRenderWindow,
                                         vtkRenderer, vtkWindowToImageFilter)
import vtkmodules.vtkRenderingOpenGL2  # noqa: F401  (the OpenGL implementations)

from fleet import vtkFleetFlyingEdges2D, vtkFleetFlyingEdges3D

if not os.environ.get("DISPLAY"):
    print("no display: skipped")
    sys.exit(77)

failures = []


def check(cond, what):
    if not cond:
        failures.append(what)
        print("FAIL:", what)


class Scene:
    """One render window showing one filter's output, coloured by its scalars' range."""

    def __init__(self, f):
        self.filter = f
        self.mapper = vtkPolyDataMapper()
        self.mapper.SetInputConnection(f.GetOutputPort())
        actor = vtkActor()
        actor.SetMapper(self.mapper)
        self.renderer = vtkRenderer()
        self.renderer.AddActor(actor)
        self.window = vtkRenderWindow()
        self.window.SetOffScreenRendering(1)
        self.window.SetSize(200, 160)
        self.window.AddRenderer(self.renderer)

    def picture(self):
        self.filter.Update()
        scalars = self.filter.GetOutput().GetPointData().GetScalars()
        self.mapper.SetScalarRange(scalars.GetRange())
        # A fixed camera, so that pictures of different surfaces compare.
        cam = self.renderer.GetActiveCamera()
        cam.SetPosition(60, 45, 80)
        cam.SetFocalPoint(0, 0, 0)
        cam.SetViewUp(0, 1, 0)
        self.renderer.ResetCameraClippingRange(-30, 30, -30, 30, -30, 30)
        self.window.Render()
        grab = vtkWindowToImageFilter()
        grab.SetInput(self.window)
        grab.ReadFrontBufferOff()
        grab.Update()
        a = grab.GetOutput().GetPointData().GetScalars()
        return [a.GetValue(i) for i in range(a.GetNumberOfValues())], scalars.GetRange()


def differing(p, q):
    return sum(1 for x, y in zip(p, q) if x != y)


def contour(cls, source, values):
    f = cls()
    f.SetInputConnection(source.GetOutputPort())
    for n, v in enumerate(values):
        f.SetValue(n, v)
    f.ComputeScalarsOn()
    return f


vtkObject.GlobalWarningDisplayOff()  # Mesa's messages under Xvfb are not the test's
for cls, extent, values in ((vtkFleetFlyingEdges3D, (-20, 20, -20, 20, -20, 20), (150.0, 200.0)),
                            (vtkFleetFlyingEdges2D, (-20, 20, -20, 20, 0, 0), (130.0, 190.0))):
    source = vtkRTAnalyticSource()
    source.SetWholeExtent(*extent)
    name = cls.__name__
    reused = Scene(contour(cls, source, [values[0]]))
    before, range_before = reused.picture()
    reused.filter.SetValue(0, values[1])
    after, range_after = reused.picture()
    fresh, range_fresh = Scene(contour(cls, source, [values[1]])).picture()
    check(range_before == (values[0], values[0]), f"{name}: first range {range_before}")
    check(range_after == (values[1], values[1]), f"{name}: re-executed range {range_after}")
    check(range_fresh == range_after, f"{name}: fresh filter's range {range_fresh}")
    changed = differing(before, after)
    check(changed > 100, f"{name}: re-execution changed {changed} pixel values")
    stale = differing(after, fresh)
    check(stale == 0, f"{name}: {stale} pixel values differ from a fresh filter's picture")
    print(f"{name}: {changed} pixel values changed, {stale} differ from a fresh filter")

# The same scene with VTK's filter, as a sanity check of the scene itself.
source = vtkRTAnalyticSource()
source.SetWholeExtent(-20, 20, -20, 20, -20, 20)
vtk_scene = Scene(contour(vtkFlyingEdges3D, source, [150.0]))
p150, _ = vtk_scene.picture()
vtk_scene.filter.SetValue(0, 200.0)
p200, _ = vtk_scene.picture()
check(differing(p150, p200) > 100, "vtkFlyingEdges3D's pictures at 150 and 200 differ")

print("-", "ok" if not failures else f"{len(failures)} failure(s)")
sys.exit(1 if failures else 0)
