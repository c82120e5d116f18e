"""Fleet's ParaView plugin inside ParaView itself (pvpython, under Xvfb).

Loads the plugin from an install tree, builds pipelines on a Wavelet source, a .vti file and a
.nii volume, runs each Fleet filter next to its reference on the same input (ParaView's Contour
for the isosurface; ParaView's own VTK classes, vtkFlyingEdges2D, vtkDiscreteFlyingEdges3D/2D
and vtkFlyingEdgesPlaneCutter, for the others) and compares the outputs: points, cells, arrays
and their ranges. test_paraview_screenshot.py renders Fleet's surface.

usage: pvpython test_paraview_plugin.py PARAVIEW_PYTHONPATH PLUGIN PARAVIEW_PLUGIN_DIR INPUT_DIR
"""
import os
import sys

sys.path.insert(0, sys.argv[1])  # python3-paraview's package first, before Debian's VTK 9.1

import numpy as np  # noqa: E402
from scipy.spatial import cKDTree  # noqa: E402
from paraview import servermanager as sm  # noqa: E402
from paraview import simple as pv  # noqa: E402
from vtkmodules.numpy_interface import dataset_adapter as dsa  # noqa: E402
from vtkmodules.util.numpy_support import vtk_to_numpy  # noqa: E402
from vtkmodules.vtkFiltersCore import vtkFlyingEdges2D  # noqa: E402
from vtkmodules.vtkFiltersGeneral import (  # noqa: E402
    vtkDiscreteFlyingEdges2D, vtkDiscreteFlyingEdges3D)
from vtkmodules.vtkFiltersCore import vtkAppendPolyData, vtkFlyingEdgesPlaneCutter  # noqa: E402
from vtkmodules.vtkCommonDataModel import vtkPlane  # noqa: E402

plugin, paraview_plugins, input_dir = sys.argv[2:5]
failures = []


def check(condition, what):
    print(("ok   " if condition else "FAIL ") + what)
    if not condition:
        failures.append(what)


def fetch(proxy):
    proxy.UpdatePipeline()
    return dsa.WrapDataObject(sm.Fetch(proxy))


def cells_of(poly):
    """The cells' point ids, one row per triangle (or line segment)."""
    obj = poly.VTKObject
    cells = obj.GetPolys() if obj.GetNumberOfPolys() else obj.GetLines()
    per = 3 if obj.GetNumberOfPolys() else 2
    return vtk_to_numpy(cells.GetConnectivityArray()).reshape(-1, per)


def compare(name, fleet, reference, arrays, key=None):
    """Fleet's output against the reference's, whatever the order of points and cells: each
    point is matched to the reference's nearest (a one-to-one match within 1e-4), then the cells
    (as sets of matched points) and the point arrays are compared through that match. With a
    key array (the label of a label surface's point), points match only within a key: label
    surfaces have a point per label where labels meet."""
    check(fleet.GetNumberOfPoints() == reference.GetNumberOfPoints() and
          fleet.GetNumberOfPoints() > 0,
          f"{name}: points {fleet.GetNumberOfPoints()} == {reference.GetNumberOfPoints()}")
    check(fleet.GetNumberOfCells() == reference.GetNumberOfCells(),
          f"{name}: cells {fleet.GetNumberOfCells()} == {reference.GetNumberOfCells()}")
    if fleet.GetNumberOfPoints() != reference.GetNumberOfPoints() or fleet.GetNumberOfPoints() == 0:
        return
    fp = np.asarray(fleet.Points, dtype=np.float64)
    rp = np.asarray(reference.Points, dtype=np.float64)
    fk, rk = fp, rp
    if key is not None:
        fk = np.column_stack([fp, 1e3 * np.asarray(fleet.PointData[key], dtype=np.float64)])
        rk = np.column_stack([rp, 1e3 * np.asarray(reference.PointData[key], dtype=np.float64)])
    distance, match = cKDTree(rk).query(fk)
    check(distance.max() < 1e-4 and len(np.unique(match)) == len(match),
          f"{name}: every point matches one of the reference's (largest distance {distance.max():.2g})")
    ours = {tuple(sorted(c)) for c in match[cells_of(fleet)].tolist()}
    theirs = {tuple(sorted(c)) for c in cells_of(reference).tolist()}
    check(ours == theirs, f"{name}: the same cells ({len(ours ^ theirs)} differ)")
    for array in arrays:
        fa = fleet.PointData[array]
        ra = reference.PointData[array]
        present = not isinstance(fa, dsa.VTKNoneArray) and not isinstance(ra, dsa.VTKNoneArray)
        check(present, f"{name}: array {array} in both")
        if not present:
            continue
        fa = np.asarray(fa, dtype=np.float64).reshape(len(fp), -1)
        ra = np.asarray(ra, dtype=np.float64).reshape(len(rp), -1)[match]
        check(np.allclose(fa, ra, atol=1e-3), f"{name}: array {array} values agree (to 1e-3)")
        check(np.allclose([fa.min(), fa.max()], [ra.min(), ra.max()], atol=1e-3),
              f"{name}: array {array} range [{fa.min():.4g}, {fa.max():.4g}] as the reference's")


def vtk_reference(algorithm, image, setup):
    algorithm.SetInputData(image)
    setup(algorithm)
    algorithm.Update()
    return dsa.WrapDataObject(algorithm.GetOutput())


print("ParaView", sm.vtkSMProxyManager.GetParaViewSourceVersion())
pv.LoadPlugin(plugin, remote=False, ns=vars(pv))
# ParaView reads NIfTI through its own plugin.
pv.LoadPlugin(os.path.join(paraview_plugins, "AnalyzeNIfTIReaderWriter", "AnalyzeNIfTIReaderWriter.so"),
              remote=False, ns=vars(pv))
# ParaView's own record of the load: name, version, file.
info = sm.vtkSMProxyManager.GetProxyManager().GetPluginManager().GetLocalInformation()
loaded = [(info.GetPluginName(i), info.GetPluginVersion(i), info.GetPluginFileName(i))
          for i in range(info.GetNumberOfPlugins())
          if info.GetPluginName(i) == "FleetFilters" and info.GetPluginLoaded(i)]
print("ParaView's plugin manager:", loaded)
check(len(loaded) == 1 and os.path.samefile(loaded[0][2], plugin),
      f"plugin FleetFilters loaded from {plugin}")
for proxy in ("FleetIsosurface", "FleetContourLines", "FleetLabelSurfaces", "FleetLabelContours",
              "FleetSlice"):
    check(hasattr(pv, proxy), f"filter {proxy} is offered")
    if not hasattr(pv, proxy):
        continue
    # The XML's documentation strings reach ParaView's help: the filter's and every property's.
    instance = getattr(pv, proxy)(Input=pv.Wavelet())
    undocumented = [name for name in instance.ListProperties()
                    if not (getattr(type(instance), name).__doc__ or "").strip()]
    check("Fleet" in (type(instance).__doc__ or "") and not undocumented,
          f"filter {proxy}: its help and every property's documented (missing: {undocumented})")
    pv.Delete(instance)

# --- Isosurface against ParaView's Contour: a Wavelet source, a .vti, a .nii -----------------
wavelet = pv.Wavelet(WholeExtent=[-31, 32, -31, 32, -31, 32])
sources = [("Wavelet", wavelet, "RTData", 157.0)]
sources.append(("sphere.vti", pv.XMLImageDataReader(FileName=[os.path.join(input_dir, "sphere.vti")]),
                None, None))
sources.append(("head.nii", pv.OpenDataFile(os.path.join(input_dir, "head.nii")), None, None))
for name, source, array, value in sources:
    source.UpdatePipeline()
    if array is None:
        array = source.PointData.keys()[0]
    lo, hi = source.PointData[array].GetRange()
    if value is None:
        value = lo + 0.37 * (hi - lo)
    kw = dict(Input=source, ContourBy=["POINTS", array], Isosurfaces=[value],
              ComputeNormals=1, ComputeGradients=1, ComputeScalars=1)
    reference = fetch(pv.Contour(**kw))
    fleet_filter = pv.FleetIsosurface(**kw)
    fleet = fetch(fleet_filter)
    compare(f"isosurface of {name} at {value:.4g}", fleet, reference, [array, "Normals", "Gradients"])
    # Fleet's own properties through the proxy: 2 threads, another backend, a sample rate.
    fleet_filter.NumberOfThreads = 2
    fleet_filter.Backend = "sequential"
    again = fetch(fleet_filter)
    check(again.GetNumberOfCells() == fleet.GetNumberOfCells(),
          f"isosurface of {name}: sequential, 2 threads give the same cells")
    fleet_filter.SampleRate = [2, 2, 2]
    coarse = fetch(fleet_filter)
    check(0 < coarse.GetNumberOfCells() < fleet.GetNumberOfCells(),
          f"isosurface of {name}: sample rate 2 gives a coarser surface "
          f"({coarse.GetNumberOfCells()} cells)")

# --- A time series (.pvd, ParaView's reader) plays through Fleet's filter ---------------------
# Scrubbed out of order, so that a filter keeping anything from one step for the next shows it.
series = pv.OpenDataFile(os.path.join(input_dir, "series.pvd"))
times = list(series.TimestepValues)
check(len(times) == 4, f"series.pvd: ParaView's reader gives {len(times)} time steps {times}")
series_array = series.PointData.keys()[0]
lo, hi = series.PointData[series_array].GetRange()
kw = dict(Input=series, ContourBy=["POINTS", series_array], Isosurfaces=[lo + 0.4137 * (hi - lo)],
          ComputeNormals=1)
fleet_series, contour_series = pv.FleetIsosurface(**kw), pv.Contour(**kw)
for t in [times[2], times[0], times[3], times[1], times[2]]:
    fleet_series.UpdatePipeline(t)
    contour_series.UpdatePipeline(t)
    fleet_step = dsa.WrapDataObject(sm.Fetch(fleet_series))
    contour_step = dsa.WrapDataObject(sm.Fetch(contour_series))
    data_time = fleet_step.VTKObject.GetInformation().Get(fleet_step.VTKObject.DATA_TIME_STEP())
    check(data_time == t, f"series at t={t}: Fleet's output is stamped with that time ({data_time})")
    compare(f"series at t={t}", fleet_step, contour_step, [series_array, "Normals"])

# --- The other filters against ParaView's VTK classes on the same images ----------------------
image = sm.Fetch(wavelet)
slice_source = pv.ExtractSubset(Input=wavelet, VOI=[-31, 32, -31, 32, 4, 4])
slice_image = sm.Fetch(slice_source)
fleet = fetch(pv.FleetContourLines(Input=slice_source, ContourBy=["POINTS", "RTData"],
                                   Isolines=[120.0, 180.0]))


def setup_2d(a):
    a.SetNumberOfContours(2)
    a.SetValue(0, 120.0)
    a.SetValue(1, 180.0)
    a.SetInputArrayToProcess(0, 0, 0, 0, "RTData")


compare("contour lines of a Wavelet slice", fleet, vtk_reference(vtkFlyingEdges2D(), slice_image, setup_2d),
        ["RTData"])

labels = pv.XMLImageDataReader(FileName=[os.path.join(input_dir, "labels.vti")])
labels.UpdatePipeline()
label_array = labels.PointData.keys()[0]
label_image = sm.Fetch(labels)
wanted = [1.0, 3.0, 7.0]


def setup_labels(a):
    a.SetNumberOfContours(len(wanted))
    for i, v in enumerate(wanted):
        a.SetValue(i, v)
    a.SetInputArrayToProcess(0, 0, 0, 0, label_array)
    a.ComputeNormalsOn() if hasattr(a, "ComputeNormalsOn") else None
    a.ComputeScalarsOn()


fleet = fetch(pv.FleetLabelSurfaces(Input=labels, LabelsBy=["POINTS", label_array], Labels=wanted,
                                    ComputeNormals=1, ComputeScalars=1))
compare("label surfaces 1, 3, 7 of a label map", fleet,
        vtk_reference(vtkDiscreteFlyingEdges3D(), label_image, setup_labels), [label_array, "Normals"],
        key=label_array)

label_slice = pv.ExtractSubset(Input=labels, VOI=[0, 47, 0, 47, 20, 20])
fleet = fetch(pv.FleetLabelContours(Input=label_slice, LabelsBy=["POINTS", label_array], Labels=wanted))


def label_lines_reference(image):
    """vtkDiscreteFlyingEdges2D run once per label, appended: given several values at once, VTK
    9.2's filter writes the last value as every point's scalar (tests/labels does the same)."""
    append = vtkAppendPolyData()
    for v in wanted:
        a = vtkDiscreteFlyingEdges2D()
        a.SetInputData(image)
        a.SetValue(0, v)
        a.SetInputArrayToProcess(0, 0, 0, 0, label_array)
        a.Update()
        append.AddInputData(a.GetOutput())
    append.Update()
    return dsa.WrapDataObject(append.GetOutput())


compare("label contours of a label-map slice", fleet, label_lines_reference(sm.Fetch(label_slice)),
        [label_array], key=label_array)

cut = pv.FleetSlice(Input=wavelet, Scalars=["POINTS", "RTData"], InterpolateAttributes=1)
cut.SliceType.Origin = [1.5, -2.25, 3.1]
cut.SliceType.Normal = [0.3, 0.5, 0.81]
fleet = fetch(cut)


def setup_plane(a):
    plane = vtkPlane()
    plane.SetOrigin(1.5, -2.25, 3.1)
    plane.SetNormal(0.3, 0.5, 0.81)
    a.SetPlane(plane)
    a.InterpolateAttributesOn()
    a.SetInputArrayToProcess(0, 0, 0, 0, "RTData")


compare("slice of a Wavelet by an oblique plane", fleet,
        vtk_reference(vtkFlyingEdgesPlaneCutter(), image, setup_plane), ["RTData"])

if failures:
    print(f"{len(failures)} check(s) failed")
    sys.exit(1)
print("all checks passed")
