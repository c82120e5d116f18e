"""The input-validation table (docs/input-validation.md) through the numpy door: each hostile
volume given to fleet.contour, fleet.marching_cubes, fleet.label_surfaces, fleet.cut_plane and
fleet.pick and fleet.pick_label give a clear error (its Python type, a message naming the problem) or a correct
result (checked against the same call on a well-formed copy, or against what must hold), never a
crash or a hang."""
import numpy as np
import pytest
from conftest import sphere

import fleet

DOORS = {
    "contour": lambda v, **kw: fleet.contour(v, 0.5, **kw),
    "marching_cubes": lambda v, **kw: fleet.marching_cubes(v, 0.5, **kw),
    "label_surfaces": lambda v, **kw: fleet.label_surfaces(v, **kw),
    "cut_plane": lambda v, **kw: fleet.cut_plane(v, (0.5, 0.5, 0.5), (0.2, 0.3, 1.0), **kw),
    "pick": lambda v, **kw: fleet.pick(v, 0.5, (-5.0, 0.5, 0.5), (1.0, 0.0, 0.0), **kw),
    "pick_label": lambda v, **kw: fleet.pick_label(v, (-5.0, 0.5, 0.5), (1.0, 0.0, 0.0), **kw),
}


def cells_of(out):
    """The cells of a door's result (a Mesh, marching_cubes' tuple, a PickHit or None)."""
    if out is None or isinstance(out, (fleet.PickHit, fleet.LabelHit)):
        return None
    if isinstance(out, tuple):
        return out[1]
    return out.cells


@pytest.mark.parametrize("door", DOORS)
@pytest.mark.parametrize("shape", [(0, 4, 4), (4, 0, 4), (1, 1, 1), (1, 1, 6)])
def test_no_cells_is_an_error(door, shape):
    with pytest.raises(ValueError):
        DOORS[door](np.zeros(shape, np.float32))


@pytest.mark.parametrize("door", DOORS)
def test_one_sample_thick(door):
    y, z = np.meshgrid(np.linspace(-1, 1, 30), np.linspace(-1, 1, 30), indexing="ij")
    v = (1.0 - y * y - z * z).astype(np.float32)[None]  # (1, 30, 30): a disc at 0.5
    if door in ("contour", "label_surfaces"):  # an image: contour lines (of every value)
        mesh = DOORS[door](v)
        assert mesh.lines is not None and len(mesh.lines) > 0
    else:
        with pytest.raises(ValueError):
            DOORS[door](v)


@pytest.mark.parametrize("door", DOORS)
def test_nan_and_infinite_samples_give_finite_output(door):
    v = sphere((20, 22, 24)).astype(np.float32)
    v[3:6, 4:9, 5:7] = np.nan
    v[10, 10, 10] = np.inf
    v[12, 11, 3] = -np.inf
    out = DOORS[door](v)
    if door == "pick":
        assert out is None or np.all(np.isfinite(out.point + out.normal))
        return
    if door == "pick_label":
        assert out is None or np.all(np.isfinite(out.point + out.face_normal))
        return
    points = out[0] if isinstance(out, tuple) else out.points
    assert np.all(np.isfinite(points))


@pytest.mark.parametrize("door", DOORS)
@pytest.mark.parametrize("bad", ["zero", "nan", "singular"])
def test_bad_placement_is_an_error(door, bad):
    v = sphere((10, 11, 12)).astype(np.float32)
    if door == "marching_cubes":
        if bad == "singular":
            pytest.skip("marching_cubes takes only a spacing")
        spacing = (1.0, 0.0, 1.0) if bad == "zero" else (1.0, float("nan"), 1.0)
        with pytest.raises(ValueError):
            DOORS[door](v, spacing=spacing)
        return
    affine = np.eye(4)
    if bad == "zero":
        affine[1, 1] = 0.0
    elif bad == "nan":
        affine[0, 3] = float("nan")
    else:
        affine[2, :3] = affine[1, :3]
    with pytest.raises(ValueError):
        DOORS[door](v, affine=affine)


@pytest.mark.parametrize("door", DOORS)
@pytest.mark.parametrize("dtype", [np.complex64, ">f4", "U1"])
def test_unsupported_dtype_is_a_type_error(door, dtype):
    v = np.zeros((5, 6, 7), dtype=dtype)
    with pytest.raises(TypeError):
        DOORS[door](v)


@pytest.mark.parametrize("door", ["contour", "label_surfaces", "cut_plane"])
def test_memory_limit(door):
    v = sphere((40, 40, 40))
    with pytest.raises(MemoryError):
        if door == "label_surfaces":
            fleet.label_surfaces((v > 0.5).astype(np.uint8), memory_limit=2000)
        elif door == "cut_plane":
            fleet.cut_plane(v, (20.0, 20.0, 20.0), (0.2, 0.3, 1.0), memory_limit=2000)
        else:
            fleet.contour(v, 0.5, memory_limit=2000)


@pytest.mark.parametrize("door", DOORS)
def test_negative_strides_read_in_place_give_the_copy_s_result(door):
    base = sphere((20, 22, 24)).astype(np.float32)
    if door in ("label_surfaces", "pick_label"):
        base = (base > 0.5).astype(np.uint8) + (base > 0.8).astype(np.uint8)
    flipped = base[::-1, :, ::-1]
    a, b = DOORS[door](flipped), DOORS[door](np.ascontiguousarray(flipped))
    if door in ("pick", "pick_label"):
        assert (a is None) == (b is None)
        if a is not None:
            np.testing.assert_allclose(a.point, b.point, atol=1e-5)
        return
    pa = a[0] if isinstance(a, tuple) else a.points
    pb = b[0] if isinstance(b, tuple) else b.points
    assert len(cells_of(a)) == len(cells_of(b)) > 0
    np.testing.assert_allclose(np.sort(pa, axis=0), np.sort(pb, axis=0), atol=1e-5)


@pytest.mark.parametrize("door", DOORS)
def test_a_broadcast_value_is_answered_or_refused_at_once(door):
    # 2^44 samples in a few bytes: contour sees one value (no surface); the others refuse it.
    v = np.broadcast_to(np.float32(1.0), (1 << 22, 1 << 22, 2))
    if door in ("contour",):
        assert len(DOORS[door](v).triangles) == 0
    elif door == "marching_cubes":
        with pytest.raises((ValueError, RuntimeError)):
            DOORS[door](v)
    else:
        with pytest.raises(ValueError, match="broadcast"):
            DOORS[door](v)


@pytest.mark.parametrize("value", [float("nan"), float("inf")])
def test_non_finite_values_are_errors(value):
    v = sphere((10, 11, 12))
    for call in (lambda: fleet.contour(v, value), lambda: fleet.pick(v, value, (0, 0, 0), (1, 0, 0)),
                 lambda: fleet.label_surfaces(v.astype(np.int32), [value]),
                 lambda: fleet.pick_label(v.astype(np.int32), (0, 0, 0), (1, 0, 0), [value]),
                 lambda: fleet.pick_label(v.astype(np.int32), (value, 0, 0), (1, 0, 0)),
                 lambda: fleet.cut_plane(v, (value, 0, 0), (0, 0, 1))):
        with pytest.raises(ValueError):
            call()
