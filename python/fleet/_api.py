"""fleet.marching_cubes (scikit-image's call) and fleet.contour (Fleet's own) on numpy arrays."""
import math
import numbers

import numpy as np

from . import _fleet
from ._mesh import LabelHit, LabelMesh, Mesh, PickHit

Cancelled = _fleet.Cancelled
backends = _fleet.backends
release_memory = _fleet.release_memory

_IDENTITY = (1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0)


def _three(value, what, kind=float):
    if isinstance(value, (numbers.Number, np.number)):
        return (kind(value),) * 3
    out = tuple(kind(v) for v in value)
    if len(out) != 3:
        raise ValueError(f"fleet: {what} must have three values (one per array axis), not {len(out)}")
    return out


def _threads(threads):
    if threads is None:
        return 0
    if int(threads) < 1:
        raise ValueError(f"fleet: threads must be at least 1, not {threads}")
    return int(threads)


def marching_cubes(volume, level=None, *, spacing=(1., 1., 1.), gradient_direction='descent',
                   step_size=1, allow_degenerate=True, method='lewiner', mask=None):
    """Marching cubes on a 3D array, as ``skimage.measure.marching_cubes``, with Fleet's Flying Edges.

    ``from fleet import marching_cubes`` replaces ``from skimage.measure import marching_cubes``:
    the same arguments, defaults, coordinate order (array axis 0 first) and return value
    ``(verts, faces, normals, values)``. The volume is read in place (any of int8 ... uint64,
    float32, float64 or bool, any strides: no float32 copy), on all threads, with the GIL
    released; Ctrl-C stops it.

    Parameters
    ----------
    volume : (M, N, P) array
    level : float, optional
        Contour value; default the mean of the smallest and largest finite sample.
    spacing : length-3 tuple of floats
        Voxel spacing along the array's axes (M, N, P).
    gradient_direction : 'descent' or 'ascent'
        'descent' (the object is greater than the exterior) winds the faces as scikit-image does;
        'ascent' the other way.
    step_size : int
        Step in voxels: every step_size-th sample along each axis (the cells scikit-image walks).
    allow_degenerate : bool
        False removes zero-area triangles and welds the vertices they share (a copy).
    method : 'lewiner' or 'lorensen'
        Both run Flying Edges, whose triangles are the marching cubes table's (those of
        method='lorensen'). 'lewiner' is accepted as the default but does not get Lewiner's
        topological disambiguation: in the rare ambiguous cells the triangles differ from
        scikit-image's 'lewiner' ones.
    mask : (M, N, P) bool array, optional
        Keeps only the triangles of the cells whose upper corner (i+1, j+1, k+1) is True, as
        scikit-image does. Fleet still contours the whole volume and filters afterwards (a copy),
        so a mask saves no time.

    Returns
    -------
    verts : (V, 3) float32, points in array-axis order times spacing.
    faces : (F, 3) int32 (int64 past 2^31 - 1 vertices).
    normals : (V, 3) float32, unit vectors towards decreasing values. Fleet's are central
        differences in world units (with spacing); scikit-image's are differences over the cell
        in index units, so they agree in direction, not to the last digit (and differ more under
        anisotropic spacing).
    values : (V,) float32. scikit-image gives a local measure of the data's range near each
        vertex; Fleet gives ``level`` at every vertex (a read-only broadcast array, no memory).

    Differences: a sample equal to ``level`` counts as inside (>=), scikit-image's as outside
    (>): on integer data at an integer level the triangles around such samples differ (give a
    level between integers for the same surface). NaN samples are outside.

    Raises
    ------
    ValueError, TypeError for bad input (as scikit-image does); RuntimeError when no surface is
    found; MemoryError when the mesh would not fit in the memory available; KeyboardInterrupt.
    """
    if not isinstance(volume, np.ndarray):
        volume = np.asarray(volume)
    if volume.ndim != 3:
        raise ValueError('Input volume should be a 3D numpy array.')
    if volume.shape[0] < 2 or volume.shape[1] < 2 or volume.shape[2] < 2:
        raise ValueError("Input array must be at least 2x2x2.")
    if method not in ('lewiner', 'lorensen'):
        raise ValueError("method should be one of 'lewiner' or 'lorensen' (Fleet has no "
                         "'_lorensen')." if method == '_lorensen' else
                         "method should be one of 'lewiner', 'lorensen' or '_lorensen'.")
    if gradient_direction not in ('descent', 'ascent'):
        raise ValueError("Incorrect input %s in `gradient_direction`, see docstring."
                         % (gradient_direction,))
    if len(spacing) != 3:
        raise ValueError("`spacing` must consist of three floats.")
    spacing = tuple(float(s) for s in spacing)
    step_size = int(step_size)
    if step_size < 1:
        raise ValueError('step_size must be at least one.')
    if mask is not None and np.shape(mask) != volume.shape:
        raise ValueError('volume and mask must have the same shape.')
    if level is None:
        lo, hi = _fleet.finite_range(volume)
        level = 0.5 * (lo + hi)
    else:
        level = float(level)

    # scikit-image's 'descent' winds faces with right-hand normals towards increasing values.
    matrix = (spacing[0], 0., 0., 0., spacing[1], 0., 0., 0., spacing[2])
    out = _fleet.extract(volume, [level], matrix, (0., 0., 0.),
                         1 if gradient_direction == 'ascent' else -1, (step_size,) * 3,
                         True, False, False, 0, "", None, 0)
    verts, faces, normals = out["points"], out["cells"], out["normals"]
    if len(verts) == 0:
        lo, hi = _fleet.finite_range(volume)
        if not lo <= level <= hi:
            raise ValueError("Surface level must be within volume data range.")
        raise RuntimeError('No surface found at the given iso value.')
    if mask is not None:
        verts, faces, normals = _apply_mask(verts, faces, normals, np.asarray(mask, bool),
                                            spacing, step_size)
    if not allow_degenerate:
        verts, faces, normals = _remove_degenerate(verts, faces, normals)
    values = np.broadcast_to(np.float32(level), (len(verts),))
    return verts, faces, normals, values


def _compact(verts, faces, normals, keep_faces):
    faces = faces[keep_faces]
    used = np.zeros(len(verts), bool)
    used[faces.ravel()] = True
    remap = np.cumsum(used, dtype=faces.dtype) - 1
    return verts[used], remap[faces], normals[used]


def _apply_mask(verts, faces, normals, mask, spacing, step):
    # A triangle lies in the cell that holds its centroid; scikit-image computes cell (i, j, k)
    # (index of its lower corner) where mask[i + step, j + step, k + step].
    centroid = verts[faces].mean(axis=1) / np.asarray(spacing, np.float64)
    cells = np.floor(centroid / step).astype(np.int64)
    upper = np.asarray(mask.shape) - 1
    corner = np.minimum((cells + 1) * step, upper)
    keep = mask[corner[:, 0], corner[:, 1], corner[:, 2]]
    return _compact(verts, faces, normals, keep)


def _remove_degenerate(verts, faces, normals):
    # Points at the same place (crossings at a sample equal to the level) become one; triangles
    # left with a repeated vertex go.
    _, first, inverse = np.unique(verts, axis=0, return_index=True, return_inverse=True)
    faces = first[inverse.ravel()][faces].astype(faces.dtype)
    keep = (faces[:, 0] != faces[:, 1]) & (faces[:, 1] != faces[:, 2]) & (faces[:, 0] != faces[:, 2])
    return _compact(verts, faces, normals, keep)


def _placement(spacing, origin, affine):
    """The 3x3 matrix and offset of world = matrix @ index + offset, from spacing and origin or
    an affine."""
    if affine is not None:
        if spacing is not None or origin is not None:
            raise ValueError("fleet: give either affine or spacing and origin, not both")
        a = np.asarray(affine, dtype=np.float64)
        if a.shape not in ((4, 4), (3, 4)):
            raise ValueError(f"fleet: affine must be 4x4 or 3x4, not {a.shape}")
        if a.shape == (4, 4) and not np.array_equal(a[3], [0., 0., 0., 1.]):
            raise ValueError("fleet: affine's last row must be (0, 0, 0, 1)")
        det = float(np.linalg.det(a[:3, :3]))
        m = tuple(float(x) for x in a[:3, :3].ravel())
        offset = tuple(float(x) for x in a[:3, 3])
    else:
        # Diagonal: no numpy (a few microseconds a call, which weigh on small volumes).
        s = _three(1.0 if spacing is None else spacing, "spacing")
        offset = _three(0.0 if origin is None else origin, "origin")
        det = s[0] * s[1] * s[2]
        m = (s[0], 0.0, 0.0, 0.0, s[1], 0.0, 0.0, 0.0, s[2])
    if not math.isfinite(det) or det == 0:
        raise ValueError("fleet: the placement (spacing or affine) is singular")
    return m, offset


def contour(volume, values, *, spacing=None, origin=None, affine=None, normals=True,
            gradients=False, scalars=False, sample_rate=1, threads=None, backend=None,
            progress=None, memory_limit=None):
    """Fleet's Flying Edges on an array: the iso-surfaces at one or several values, as a Mesh.

    The array is read in place (int8 ... uint64, float32, float64, bool; any strides, memory maps
    included) with the GIL released; the Mesh's arrays own Fleet's buffers (no copy out).

    Parameters
    ----------
    volume : (M, N, P) array, or an (M, N) image (a one-sample-thick volume gives lines)
    values : float or sequence of floats
        Contour values; the mesh holds each value's surface in turn, in the order given.
    spacing, origin : three floats each, optional
        Placement in the array's axis order: a point at array index (i, j, k) lies at
        origin + spacing * (i, j, k). Default spacing 1, origin 0.
    affine : (4, 4) or (3, 4) array, optional
        Instead of spacing and origin: world = affine @ (i, j, k, 1), as a nibabel image's
        ``affine`` (``fleet.contour(img.dataobj, 100, affine=img.affine)``).
    normals, gradients, scalars : bool
        Per-point unit normals (towards decreasing values), gradients (central differences in
        world units), the contour value in the input's dtype.
    sample_rate : int or three ints
        Every k-th sample along each array axis, in place (a quick low-resolution surface).
    threads : int, optional
        Threads for this call (default: all, or $FLEET_NUM_THREADS).
    backend : 'tbb', 'openmp' or 'sequential', optional
        The SMP backend for this call (default: the best one built, or $FLEET_BACKEND).
    progress : callable, optional
        progress(fraction) between the passes, on the calling thread; returning False stops
        the call with fleet.Cancelled.
    memory_limit : int, optional
        Most bytes the output (and separately the scratch memory) may take; default what the
        machine has available. A larger mesh raises MemoryError before anything is allocated.

    Triangles are wound with their right-hand normal towards decreasing values in world space
    (VTK's convention; the opposite of scikit-image's 'descent'), whatever the placement.

    Raises
    ------
    ValueError (bad input), TypeError (dtype), MemoryError, KeyboardInterrupt (Ctrl-C),
    fleet.Cancelled (progress returned False).
    """
    if isinstance(values, (numbers.Number, np.number)):
        values = [float(values)]
    else:
        values = [float(v) for v in values]
    m, offset = _placement(spacing, origin, affine)
    rate = _three(sample_rate, "sample_rate", int)
    if min(rate) < 1:
        raise ValueError(f"fleet: sample_rate must be at least 1, not {sample_rate}")
    out = _fleet.extract(volume, values, m, offset, 1, rate,
                         bool(normals), bool(gradients), bool(scalars), _threads(threads),
                         backend or "", progress,
                         0 if memory_limit is None else int(memory_limit))
    return Mesh._from_core(out, values)


def label_surfaces(labels, which="all", *, background=0, spacing=None, origin=None, affine=None,
                   normals=True, gradients=False, scalars=True, shared_boundaries=False,
                   threads=None, backend=None, progress=None, memory_limit=None):
    """Every label's surface of a label map (a segmentation), in one pass, as a LabelMesh.

    What ``vtkDiscreteFlyingEdges3D`` gives with one contour value per label: label L's region
    is the samples equal to L; its surface passes through the midpoints of the edges between L
    and any other value, with the marching-cubes triangles of VTK's table, facing out of the
    region. Each label's surface has its own points (a boundary between two labels is in both).
    The array is read in place (int8 ... uint64, float32, float64, bool), with the GIL released.

    A 2D label image (an (M, N) array, or one sample thick along an axis) gets every label's
    contour lines instead, as ``vtkDiscreteFlyingEdges2D`` gives them: ``lines`` (m, 2) with the
    label on their left, no normals, no shared-boundary form.

    Parameters
    ----------
    labels : (M, N, P) array, or an (M, N) image
    which : 'all', a range, or a sequence of label values
        'all': every value present except ``background``, ascending. A ``range(a, b)`` (step
        1): every value present in [a, b - 1], ascending. A sequence: those labels in the order
        given (a label that is absent gets an empty surface).
    background : number
        The label 'all' leaves out (default 0).
    spacing, origin, affine : placement, as for fleet.contour.
    normals, gradients : bool
        As VTK's discrete filter: from the gradient of the label values (so a normal points from
        the larger label to the smaller one).
    scalars : bool
        Per-point label value, in the input's dtype (VTK's default: on).
    shared_boundaries : bool
        Instead of one closed surface per label: every boundary between two values once (at
        least one of them a selected label), its points shared, each triangle's pair of values
        in ``cell_labels`` ((m, 2), larger first, facing out of the larger); no point scalars,
        no per-label offsets (docs/labels.md says exactly what holds).
    threads, backend, progress, memory_limit : as for fleet.contour.

    Returns
    -------
    LabelMesh: a Mesh with ``labels`` (the labels in output order), ``point_offsets`` and
    ``cell_offsets`` (label n's points and triangles are [offsets[n], offsets[n + 1])), and
    ``label(value)`` for one label's surface.

    Raises
    ------
    ValueError (bad input, a NaN label), TypeError (dtype), MemoryError, KeyboardInterrupt,
    fleet.Cancelled.
    """
    select, listed, bounds = _label_selection(which)
    m, offset = _placement(spacing, origin, affine)
    out = _fleet.label_surfaces(labels, select, listed, bounds, float(background), m, offset,
                                bool(normals), bool(gradients), bool(scalars),
                                bool(shared_boundaries), _threads(threads), backend or "", progress,
                                0 if memory_limit is None else int(memory_limit))
    return LabelMesh._from_labels(out)


def _label_selection(which):
    """fleet.label_surfaces' ``which`` as the core's (select, labels, range)."""
    select, listed, bounds = "all", [], (0.0, 0.0)
    if isinstance(which, str):
        if which != "all":
            raise ValueError(f"fleet: which must be 'all', a range or a sequence of labels, not {which!r}")
    elif isinstance(which, range):
        if which.step != 1 or len(which) == 0:
            raise ValueError(f"fleet: a range of labels needs step 1 and at least one label, not {which}")
        select, bounds = "range", (float(which.start), float(which.stop - 1))
    else:
        vals = [which] if isinstance(which, (numbers.Number, np.number)) else list(which)
        if not vals:
            raise ValueError("fleet: no labels given")
        select, listed = "list", [float(v) for v in vals]
    return select, listed, bounds


def _placement_only(spacing, affine):
    """The placement of fleet.cut_plane and fleet.pick (whose ``origin`` is the plane's or the
    ray's): spacing, or an affine (which holds the volume's offset)."""
    return _placement(spacing, None, affine)


def _point(value, what):
    out = tuple(float(v) for v in value)
    if len(out) != 3:
        raise ValueError(f"fleet: {what} must have three coordinates, not {len(out)}")
    return out


def cut_plane(volume, origin, normal, *, spacing=None, affine=None, normals=False, scalars=True,
              sample_rate=1, threads=None, backend=None, progress=None, memory_limit=None):
    """The slice of a volume by a plane: the triangles where the plane cuts its cells, as a Mesh.

    What ``vtkFlyingEdgesPlaneCutter`` gives: one point where the plane crosses each grid edge,
    with the data interpolated there (``scalars``, in the input's dtype). Only the rows of cells
    the plane reaches are visited, so a cut costs what its area costs, not the volume. The array
    is read in place with the GIL released.

    Parameters
    ----------
    volume : (M, N, P) array
    origin, normal : three floats each
        A point of the plane and its normal (any length, not zero), in world coordinates.
    spacing, affine : placement, as for fleet.contour (an affine also moves the volume).
    normals : bool
        Per-point normals: the unit plane normal, negated (VTK's).
    scalars : bool
        The data at each point.
    sample_rate : int or three ints
        Every k-th sample along each array axis (a coarse cut while the plane moves).
    threads, backend, progress, memory_limit : as for fleet.contour.

    Triangles are wound with their right-hand normal along -normal in the world.

    Raises
    ------
    ValueError (bad input, a zero normal), TypeError (dtype), MemoryError, KeyboardInterrupt,
    fleet.Cancelled.
    """
    m, offset = _placement_only(spacing, affine)
    rate = _three(sample_rate, "sample_rate", int)
    if min(rate) < 1:
        raise ValueError(f"fleet: sample_rate must be at least 1, not {sample_rate}")
    out = _fleet.cut_plane(volume, _point(origin, "origin"), _point(normal, "normal"), m, offset,
                           rate, bool(normals), bool(scalars), _threads(threads), backend or "",
                           progress, 0 if memory_limit is None else int(memory_limit))
    return Mesh._from_core(out, [])


def pick(volume, value, origin, direction, *, spacing=None, affine=None,
         max_distance=float("inf")):
    """The first point where a ray meets the iso-surface fleet.contour extracts, or None.

    The ray (``origin``, ``direction``, world coordinates) is walked through the cells it
    crosses, and each is tested against exactly the triangles ``fleet.contour(volume, value)``
    draws: no mesh is built, so a pick after the value changes costs what any pick costs.

    Parameters
    ----------
    volume : (M, N, P) array
    value : float
    origin, direction : three floats each (direction any length, not zero)
    spacing, affine : placement, as for fleet.contour.
    max_distance : float
        The farthest hit wanted, in world units.

    Returns
    -------
    PickHit (point, distance, normal, face_normal, cell, barycentric, front_face) or None.

    Raises
    ------
    ValueError (bad input), TypeError (dtype).
    """
    m, offset = _placement_only(spacing, affine)
    hit = _fleet.pick(volume, float(value), _point(origin, "origin"),
                      _point(direction, "direction"), float(max_distance), m, offset)
    return None if hit is None else PickHit(**hit)


def pick_label(labels, origin, direction, which="all", *, background=0, spacing=None,
               affine=None, max_distance=float("inf")):
    """The first point where a ray meets the surfaces fleet.label_surfaces extracts, or None.

    The ray (``origin``, ``direction``, world coordinates) is walked through the cells it
    crosses, and each is tested against exactly the triangles ``fleet.label_surfaces(labels,
    which, background=background)`` draws: no mesh is built. Where two labels meet, both of
    their surfaces pass through the boundary; the hit names the label the ray enters.

    Parameters
    ----------
    labels : (M, N, P) array
    origin, direction : three floats each (direction any length, not zero)
    which, background : the labels, as for fleet.label_surfaces.
    spacing, affine : placement, as for fleet.contour.
    max_distance : float
        The farthest hit wanted, in world units.

    Returns
    -------
    LabelHit (point, distance, label, entering, face_normal, cell, barycentric, front_face) or
    None.

    Raises
    ------
    ValueError (bad input), TypeError (dtype).
    """
    select, listed, bounds = _label_selection(which)
    m, offset = _placement_only(spacing, affine)
    hit = _fleet.pick_label(labels, select, listed, bounds, float(background),
                            _point(origin, "origin"), _point(direction, "direction"),
                            float(max_distance), m, offset)
    return None if hit is None else LabelHit(**hit)
