/**
 * @class   vtkFleetSurfacePicker
 * @brief   picks the isosurface of a vtkFleetFlyingEdges3D by a ray, without a locator
 *
 * vtkFleetSurfacePicker finds where a ray first meets the surface that a vtkFleetFlyingEdges3D
 * extracts from its input, by walking the ray through the input image's cells (fleet::
 * pick_surface, fleet/pick.h): no cell locator is built over the output, so nothing is rebuilt
 * when the contour value or the input changes, and a pick reads only the cells the ray crosses.
 * The hit lies on the filter's own triangles (the same points, bitwise).
 *
 * The ray comes from a 3D pose (Pick3DRay(position, orientation, renderer), as VTK's VR
 * interactors call it: the orientation is VTK's (angle in degrees, axis) rotating the view
 * direction (0, 0, -1), the ray as long as the camera's far clipping distance), a plain origin
 * and direction (Pick3DRay(origin, direction)), or a display position through the renderer's
 * active camera (Pick(x, y, z, renderer): from the near to the far clipping plane).
 *
 * After a pick, GetPickPosition() is the hit, GetPickNormal() the surface's normal there (the
 * filter's point normals interpolated), GetCellId() the id of the triangle in the filter's output
 * polydata, or -1 when that output is not current, GetPickedValue() the contour value whose
 * surface was hit, and GetDataSet() the filter's input. The cell id is found without a mesh
 * walk: the output holds each contour value's triangles in turn, ordered by their grid cell
 * (z, then y, then x) and by their order within it, so a binary search over the output's
 * triangles, each probe mapped to its grid cell from its points (fleet's per-cell triangles
 * break the ties of triangles on a cell face), finds the hit cell's first triangle in about
 * log2(triangles) probes; the triangle's points are then checked bitwise.
 *
 * With several contour values the nearest hit over all of them wins. The filter's sample rate is
 * honoured in the strided mode (the picked surface is the one drawn); in the averaged mode the
 * full-resolution surface is picked (and no cell id is given). The prop-picking machinery of
 * vtkPicker (pick lists, actors, tolerance) is not used: the filter's surface is the only target.
 * Errors (no filter, no image input, no scalars, an unusable array) are reported with
 * vtkErrorMacro and the pick fails (returns 0).
 *
 * @sa vtkFleetFlyingEdges3D vtkCellPicker vtkPicker
 */
#ifndef vtkFleetSurfacePicker_h
#define vtkFleetSurfacePicker_h

#include <vtkPicker.h>

#include <memory>

class vtkFleetFlyingEdges3D;

class vtkFleetSurfacePicker : public vtkPicker {
public:
  static vtkFleetSurfacePicker* New();
  vtkTypeMacro(vtkFleetSurfacePicker, vtkPicker);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  /** The filter whose surface is picked (its input image and its contour values). */
  void SetSurfaceFilter(vtkFleetFlyingEdges3D* filter);
  vtkGetObjectMacro(SurfaceFilter, vtkFleetFlyingEdges3D);

  /**
   * When on (off by default), the first pick on an input builds per-row min/max metadata of it
   * (one read of the whole image, a 32nd of its memory), which later picks use to skip the cells
   * that cannot hold the surface; rebuilt when the input changes, not when the value does.
   */
  vtkSetMacro(UseRowRanges, bool);
  vtkGetMacro(UseRowRanges, bool);
  vtkBooleanMacro(UseRowRanges, bool);

  /** Pick through the renderer's active camera at display position (x, y); z is ignored. */
  int Pick(double selectionX, double selectionY, double selectionZ, vtkRenderer* renderer) override;
  int Pick(double selectionPt[3], vtkRenderer* ren)
  {
    return this->Pick(selectionPt[0], selectionPt[1], selectionPt[2], ren);
  }

  /**
   * Pick along the ray from @p pos (world) in the direction that the orientation @p wori
   * (angle in degrees, then the axis) gives the view direction (0, 0, -1), up to the far
   * clipping distance of @p ren's active camera (no limit without a renderer).
   */
  int Pick3DRay(double pos[3], double wori[4], vtkRenderer* ren) override;

  /** Pick along the ray from @p origin in @p direction (world; need not be unit), unbounded. */
  int Pick3DRay(const double origin[3], const double direction[3]);

  /** The unit surface normal at the last hit ((0, 0, 0) when nothing was picked). */
  vtkGetVector3Macro(PickNormal, double);

  /** The triangle's id in the filter's output, or -1 (see the class comment). */
  vtkGetMacro(CellId, vtkIdType);

  /** The structured index (i, j, k) of the grid cell of the last hit. */
  vtkGetVector3Macro(CellIJK, int);

  /** The contour value whose surface the last pick hit (the scalar value at the hit). */
  vtkGetMacro(PickedValue, double);

  /** Distance from the ray's origin to the last hit, in world units. */
  vtkGetMacro(PickDistance, double);

protected:
  vtkFleetSurfacePicker();
  ~vtkFleetSurfacePicker() override;

  void Initialize() override;
  /** Picks along the ray from @p origin in @p direction, up to @p max_distance (world). */
  int PickRay(const double origin[3], const double direction[3], double max_distance);

  vtkFleetFlyingEdges3D* SurfaceFilter = nullptr;
  bool UseRowRanges = false;
  double PickNormal[3] = {0.0, 0.0, 0.0};
  vtkIdType CellId = -1;
  int CellIJK[3] = {0, 0, 0};
  double PickedValue = 0.0;
  double PickDistance = 0.0;

private:
  struct Internals;
  std::unique_ptr<Internals> Impl;

  vtkFleetSurfacePicker(const vtkFleetSurfacePicker&) = delete;
  void operator=(const vtkFleetSurfacePicker&) = delete;
};

#endif
