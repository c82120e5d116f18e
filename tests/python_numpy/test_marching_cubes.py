"""fleet.marching_cubes against skimage.measure.marching_cubes: vertices, faces, winding."""
import numpy as np
import pytest
from conftest import gyroid, match_points, same_surface, sphere

import fleet

skimage_measure = pytest.importorskip("skimage.measure")
pytest.importorskip("scipy.spatial")
sk_mc = skimage_measure.marching_cubes

TOL = 1e-5  # in cells (times the spacing)


def compare(volume, level, spacing=(1.0, 1.0, 1.0), **kw):
    ours = fleet.marching_cubes(volume, level, spacing=spacing, method="lorensen", **kw)
    ref = sk_mc(np.asarray(volume), level, spacing=spacing, method="lorensen", **kw)
    same_surface(ours[0], ours[1], ref[0], ref[1], TOL * max(abs(s) for s in spacing))
    return ours, ref


@pytest.mark.parametrize("field", [sphere, gyroid])
@pytest.mark.parametrize("gradient_direction", ["descent", "ascent"])
def test_same_surface_as_skimage(field, gradient_direction):
    v = field().astype(np.float32)
    compare(v, 0.3, gradient_direction=gradient_direction)


def test_return_types_like_skimage():
    v = sphere().astype(np.float32)
    verts, faces, normals, values = fleet.marching_cubes(v, 0.3)
    assert verts.dtype == np.float32 and verts.shape[1] == 3
    assert faces.dtype == np.int32 and faces.shape[1] == 3
    assert normals.dtype == np.float32 and normals.shape == verts.shape
    assert values.dtype == np.float32 and values.shape == (len(verts),)
    np.testing.assert_allclose(np.linalg.norm(normals, axis=1), 1.0, atol=1e-5)


def test_default_method_and_level():
    v = sphere().astype(np.float32)
    ours = fleet.marching_cubes(v)  # lewiner, level (min + max) / 2
    ref = sk_mc(v)
    match_points(ours[0], ref[0], TOL)  # no ambiguous cell on a sphere


@pytest.mark.parametrize("dtype", [np.int8, np.uint8, np.int16, np.uint16, np.int32, np.uint32,
                                   np.int64, np.uint64, np.float32, np.float64])
def test_every_dtype(dtype):
    f = sphere()
    if np.issubdtype(dtype, np.integer):
        info = np.iinfo(dtype)
        lo, hi = max(info.min, -100), min(info.max, 100)
        v = np.round(lo + (f - f.min()) / (f.max() - f.min()) * (hi - lo)).astype(dtype)
        level = 0.5 * (lo + hi) + 0.5  # between integers: >= and > agree
    else:
        v, level = f.astype(dtype), 0.3
    compare(v, level)


def test_bool_volume_read_as_uint8():
    v = sphere() > 0.3
    ours = fleet.marching_cubes(v, 0.5, method="lorensen")
    ref = sk_mc(v, 0.5, method="lorensen")
    same_surface(ours[0], ours[1], ref[0], ref[1], TOL)


def test_anisotropic_spacing():
    compare(gyroid().astype(np.float32), 0.2, spacing=(0.5, 1.25, 3.0))


@pytest.mark.parametrize("view", [
    lambda a: np.asfortranarray(a),
    lambda a: a[::2, 1::3, ::2],
    lambda a: a[::-1, :, ::-2],
    lambda a: a.transpose(1, 0, 2),
    lambda a: np.ascontiguousarray(a.transpose(2, 0, 1)).transpose(1, 2, 0),
])
def test_non_contiguous_input(view):
    compare(view(gyroid((48, 50, 52)).astype(np.float32)), 0.1)


def test_step_size_like_skimage():
    v = sphere((41, 45, 49)).astype(np.float32)
    ours = fleet.marching_cubes(v, 0.3, step_size=3, method="lorensen")
    ref = sk_mc(v, 0.3, step_size=3, method="lorensen")
    same_surface(ours[0], ours[1], ref[0], ref[1], TOL * 3)


def test_orientation_by_gradient_direction():
    v = sphere().astype(np.float32)  # high inside
    for direction, outward in (("descent", False), ("ascent", True)):
        verts, faces, normals, _ = fleet.marching_cubes(v, 0.3, gradient_direction=direction)
        a, b, c = (verts[faces[:, i]] for i in range(3))
        face_normal = np.cross(b - a, c - a)
        out = np.einsum("ij,ij->i", face_normal, (a + b + c) / 3 - verts.mean(axis=0)) > 0
        assert out.all() == outward and (~out).all() == (not outward)
        # normals point to decreasing values (outwards here) either way, as scikit-image's
        assert (np.einsum("ij,ij->i", normals, verts - verts.mean(axis=0)) > 0).all()


def test_normals_agree_with_skimage():
    v = sphere((60, 60, 60)).astype(np.float32)
    ours = fleet.marching_cubes(v, 0.3, method="lorensen")
    ref = sk_mc(v, 0.3, method="lorensen")
    to_ref = match_points(ours[0], ref[0], TOL)
    cos = np.einsum("ij,ij->i", ours[2], ref[2][to_ref])
    assert cos.min() > 0.99  # both are data gradients, computed differently


def test_mask_like_skimage():
    v = sphere().astype(np.float32)
    mask = np.zeros(v.shape, bool)
    mask[: v.shape[0] // 2] = True
    ours = fleet.marching_cubes(v, 0.3, method="lorensen", mask=mask)
    ref = sk_mc(v, 0.3, method="lorensen", mask=mask)
    same_surface(ours[0], ours[1], ref[0], ref[1], TOL)


def test_remove_degenerate():
    v = np.zeros((6, 6, 6), np.float32)
    v[2:4, 2:4, 2:4] = 1.0
    verts, faces, _, _ = fleet.marching_cubes(v, 1.0, allow_degenerate=False)
    a, b, c = (verts[faces[:, i]] for i in range(3))
    assert (np.linalg.norm(np.cross(b - a, c - a), axis=1) > 0).all()


def test_mri_volume(mri):
    volume, _ = mri
    level = float(np.percentile(volume, 60)) + 0.5
    compare(volume, level)
    compare(volume.astype(np.float32), level, spacing=(1.0, 1.2, 3.0))


def test_errors_like_skimage():
    v = sphere().astype(np.float32)
    with pytest.raises(ValueError):
        fleet.marching_cubes(v[0], 0.3)
    with pytest.raises(ValueError):
        fleet.marching_cubes(v[:1], 0.3)
    with pytest.raises(ValueError, match="within volume data range"):
        fleet.marching_cubes(v, 5.0)
    with pytest.raises(RuntimeError, match="No surface"):
        fleet.marching_cubes(np.zeros((4, 4, 4), np.float32), 0.0)
    with pytest.raises(ValueError):
        fleet.marching_cubes(v, 0.3, method="chernyaev")
    with pytest.raises(ValueError):
        fleet.marching_cubes(v, 0.3, gradient_direction="up")
    with pytest.raises(ValueError):
        fleet.marching_cubes(v, 0.3, spacing=(1, 1))
    with pytest.raises(ValueError):
        fleet.marching_cubes(v, 0.3, step_size=0)
    with pytest.raises(ValueError, match="finite"):
        fleet.marching_cubes(v, float("nan"))
    with pytest.raises(TypeError, match="float16"):
        fleet.marching_cubes(v.astype(np.float16), 0.3)
    with pytest.raises(TypeError, match="complex"):
        fleet.marching_cubes(v.astype(np.complex64), 0.3)
    with pytest.raises(TypeError, match="byte order"):
        fleet.marching_cubes(v.astype(">f4"), 0.3)
