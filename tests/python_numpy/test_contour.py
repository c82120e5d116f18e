"""fleet.contour against VTK's Flying Edges; zero copy, errors, MemoryError, Ctrl-C."""
import os
import signal
import threading
import time
import tracemalloc

import numpy as np
import pytest
from conftest import area_and_volume, gyroid, same_mesh, sphere

import fleet


def vtk_contour(volume, values, spacing=(1.0, 1.0, 1.0), cls_name="vtkFlyingEdges3D"):
    """VTK's filter on a C-order array through numpy_to_vtk (x = the array's last axis)."""
    numpy_support = pytest.importorskip("vtkmodules.util.numpy_support")
    from vtkmodules.vtkCommonDataModel import vtkImageData
    from vtkmodules import vtkFiltersCore

    cls = getattr(vtkFiltersCore, cls_name, None) or getattr(fleet, cls_name)
    volume = np.ascontiguousarray(volume)
    img = vtkImageData()
    img.SetDimensions(*volume.shape[::-1])
    img.SetSpacing(*spacing[::-1])
    img.GetPointData().SetScalars(numpy_support.numpy_to_vtk(volume.ravel(), deep=False))
    f = cls()
    f.SetInputData(img)
    for i, v in enumerate(values):
        f.SetValue(i, v)
    f.ComputeNormalsOn()
    f.Update()
    pd = f.GetOutput()
    # To array-axis order: reversing the coordinates mirrors, so the winding is reversed too.
    pts = numpy_support.vtk_to_numpy(pd.GetPoints().GetData())[:, ::-1]
    conn = numpy_support.vtk_to_numpy(pd.GetPolys().GetConnectivityArray()).reshape(-1, 3)[:, ::-1]
    normals = numpy_support.vtk_to_numpy(pd.GetPointData().GetNormals())[:, ::-1]
    return pts, conn, normals


@pytest.mark.parametrize("cls_name", ["vtkFlyingEdges3D", "vtkFleetFlyingEdges3D"])
@pytest.mark.parametrize("field", [sphere, gyroid])
def test_same_as_vtk(cls_name, field):
    pytest.importorskip("vtkmodules")
    pytest.importorskip("scipy.spatial")
    if cls_name.startswith("vtkFleet"):
        try:
            getattr(fleet, cls_name)
        except AttributeError:
            pytest.skip("the VTK wrapping was not built")
    v = field().astype(np.float32)
    spacing = (0.5, 1.0, 2.0)
    mesh = fleet.contour(v, [0.1, 0.3], spacing=spacing)
    pts, conn, normals = vtk_contour(v, [0.1, 0.3], spacing, cls_name)
    # Points identical as sets, the same triangles with VTK's winding, and the same normals:
    # the core's triangles are VTK's own (its case table comes from vtkMarchingCubesTriangleCases).
    same_mesh(mesh.points, mesh.triangles, pts, conn, 1e-5 * max(spacing))
    order = np.lexsort(mesh.points.T)
    ref_order = np.lexsort(pts.T)
    np.testing.assert_allclose(mesh.normals[order], normals[ref_order], atol=1e-5)
    if cls_name.startswith("vtkFleet"):
        # The same core on the same samples, placed through a permutation here and axis-aligned
        # there: the same points and normals, bit for bit and in the same order.
        np.testing.assert_array_equal(mesh.points, pts)
        np.testing.assert_array_equal(mesh.normals, normals)


def test_winding_is_vtks_whatever_the_placement():
    v = sphere().astype(np.float32)  # high inside: normals and right-hand normals point out
    for kw in ({}, {"spacing": (1, -2, 1)}, {"affine": np.diag([-2.0, 1.0, 3.0, 1.0])}):
        for data in (v, np.asfortranarray(v), v.transpose(1, 2, 0)):
            m = fleet.contour(data, 0.3, **kw)
            area, vol = area_and_volume(m.points, m.triangles)
            assert vol > 0, kw
            c = m.points.mean(axis=0)
            assert (np.einsum("ij,ij->i", m.normals, m.points - c) > 0).mean() > 0.99


def test_affine_like_nibabel(mri):
    volume, affine = mri
    level = float(np.percentile(volume, 60)) + 0.5
    world = fleet.contour(volume, level, affine=affine)
    index = fleet.contour(volume, level)
    expected = index.points @ affine[:3, :3].T + affine[:3, 3]
    np.testing.assert_allclose(np.sort(world.points, axis=0), np.sort(expected, axis=0),
                               atol=1e-3)
    assert len(world.triangles) == len(index.triangles)


def test_sample_rate_and_several_values():
    v = gyroid((49, 41, 37)).astype(np.float32)
    low = fleet.contour(v, [0.05, 0.5], sample_rate=(2, 4, 3))
    ref = fleet.contour(np.ascontiguousarray(v[::2, ::4, ::3]), [0.05, 0.5], spacing=(2, 4, 3))
    np.testing.assert_array_equal(low.points, ref.points)
    np.testing.assert_array_equal(low.triangles, ref.triangles)
    assert low.values == (0.05, 0.5)


def test_image_gives_lines():
    y, x = np.mgrid[-1:1:50j, -1:1:60j]
    img = (x * x + y * y).astype(np.float32)
    m = fleet.contour(img, 0.5)
    assert m.triangles is None and m.lines.shape[1] == 2 and len(m.lines) > 0
    r = np.hypot(m.points[:, 0] * 2 / 49 - 1, m.points[:, 1] * 2 / 59 - 1)
    np.testing.assert_allclose(r, np.sqrt(0.5), atol=0.02)
    m3 = fleet.contour(img[:, None, :], 0.5)  # one sample thick along an axis of a 3D array
    assert len(m3.lines) == len(m.lines)


def test_deterministic_across_backends_and_threads():
    v = gyroid().astype(np.float64)
    ref = fleet.contour(v, 0.2, backend="sequential")
    for backend in fleet.backends():
        for threads in (1, 2):
            m = fleet.contour(v, 0.2, backend=backend, threads=threads, gradients=True,
                              scalars=True)
            np.testing.assert_array_equal(m.points, ref.points)
            np.testing.assert_array_equal(m.triangles, ref.triangles)
            assert m.scalars.dtype == np.float64 and (m.scalars == 0.2).all()


def test_zero_copy_out():
    v = sphere().astype(np.float32)
    m = fleet.contour(v, 0.3, gradients=True)
    verts, faces, normals, values = fleet.marching_cubes(v, 0.3)
    for a in (m.points, m.triangles, m.normals, m.gradients, verts, faces, normals):
        assert not a.flags.owndata and type(a.base).__name__ == "PyCapsule"
        assert a.flags.c_contiguous
    assert np.shares_memory(m.points, m.points.base) is not None
    assert values.strides == (0,)  # the level, broadcast


def test_zero_copy_in():
    # numpy reports its allocations to tracemalloc; Fleet's buffers are its own.
    v = np.asfortranarray(sphere((128, 128, 128)))[::-1]  # float64, 16 MiB, not C-contiguous
    tracemalloc.start()
    fleet.marching_cubes(v, 0.3)
    fleet.contour(v, [0.2, 0.3], sample_rate=2)
    _, peak = tracemalloc.get_traced_memory()
    tracemalloc.stop()
    assert peak < 1 << 20, peak


def test_memory_map(tmp_path):
    v = gyroid().astype(np.int16 if False else np.float32)
    path = tmp_path / "v.npy"
    np.save(path, v)
    mm = np.load(path, mmap_mode="r")
    m = fleet.contour(mm, 0.2)
    ref = fleet.contour(v, 0.2)
    np.testing.assert_array_equal(m.points, ref.points)


def test_errors():
    v = sphere().astype(np.float32)
    with pytest.raises(TypeError, match="float16"):
        fleet.contour(v.astype(np.float16), 0.3)
    with pytest.raises(TypeError):
        fleet.contour("not an array", 0.3)
    with pytest.raises(ValueError, match="3D"):
        fleet.contour(np.zeros((2, 2, 2, 2), np.float32), 0.3)
    with pytest.raises(ValueError, match="finite"):
        fleet.contour(v, float("nan"))
    with pytest.raises(ValueError):
        fleet.contour(v, [])
    with pytest.raises(ValueError, match="multiple of the item size"):
        rec = np.zeros((4, 4, 4), dtype=[("a", "<f4"), ("b", "u1")])
        fleet.contour(rec["a"], 0.3)
    with pytest.raises(ValueError):
        fleet.contour(v, 0.3, spacing=(1, 0, 1))
    with pytest.raises(ValueError):
        fleet.contour(v, 0.3, affine=np.zeros((4, 4)))
    with pytest.raises(ValueError):
        fleet.contour(v, 0.3, backend="cuda")
    with pytest.raises(ValueError):
        fleet.contour(v, 0.3, sample_rate=0)


def test_memory_error_before_allocating():
    v = sphere().astype(np.float32)
    with pytest.raises(MemoryError, match="memory limit"):
        fleet.contour(v, 0.3, memory_limit=4096)
    assert len(fleet.contour(v, 0.3).points) > 0  # and nothing is left broken


def test_constant_broadcast_volume():
    v = np.broadcast_to(np.float32(1.0), (20, 20, 20))
    assert len(fleet.contour(v, 0.5).points) == 0


def test_progress_and_cancel():
    v = gyroid().astype(np.float32)
    seen = []
    fleet.contour(v, [0.1, 0.2], progress=seen.append)
    assert seen and seen == sorted(seen) and seen[-1] <= 1.0
    with pytest.raises(fleet.Cancelled):
        fleet.contour(v, 0.1, progress=lambda f: False)

    def boom(f):
        raise ZeroDivisionError

    with pytest.raises(ZeroDivisionError):
        fleet.contour(v, 0.1, progress=boom)


@pytest.mark.skipif(threading.current_thread() is not threading.main_thread(),
                    reason="signals go to the main thread")
def test_ctrl_c_cancels_promptly():
    v = gyroid((256, 256, 256)).astype(np.float32)
    values = list(np.linspace(-1, 1, 60))
    t0 = time.perf_counter()
    fleet.contour(v[:64], values[:4])
    small = time.perf_counter() - t0
    timer = threading.Timer(0.05, os.kill, (os.getpid(), signal.SIGINT))
    t0 = time.perf_counter()
    timer.start()
    with pytest.raises(KeyboardInterrupt):
        fleet.contour(v, values, normals=False)
    elapsed = time.perf_counter() - t0
    timer.join()
    assert elapsed < 0.05 + max(0.5, 4 * small), elapsed


def test_to_vtk_shares_buffers():
    numpy_support = pytest.importorskip("vtkmodules.util.numpy_support")
    v = sphere().astype(np.float32)
    m = fleet.contour(v, 0.3, scalars=True)
    pd = m.to_vtk()
    assert pd.GetNumberOfPoints() == len(m.points) and pd.GetNumberOfPolys() == len(m.triangles)
    pts = numpy_support.vtk_to_numpy(pd.GetPoints().GetData())
    assert np.shares_memory(pts, m.points)
    conn = numpy_support.vtk_to_numpy(pd.GetPolys().GetConnectivityArray())
    assert np.shares_memory(conn, m.triangles)
    del m
    assert pd.GetNumberOfPoints() == len(pts)


def test_package_imports_without_vtk(tmp_path):
    import subprocess
    import sys

    code = ("import sys; sys.modules['vtkmodules'] = None; import fleet; "
            "assert 'vtkmodules' not in sys.modules or sys.modules['vtkmodules'] is None; "
            "import numpy as np; print(len(fleet.contour(np.random.rand(8, 8, 8), 0.5).points))")
    subprocess.run([sys.executable, "-c", code], check=True)
