/**
 * @class   vtkFleetDiscreteFlyingEdges3D
 * @brief   Fleet's label-map surfaces: a drop-in, faster vtkDiscreteFlyingEdges3D
 *
 * vtkFleetDiscreteFlyingEdges3D derives from vtkDiscreteFlyingEdges3D and keeps its whole public
 * interface and defaults (SetValue, GenerateValues, SetNumberOfContours, ComputeNormals,
 * ComputeGradients, ComputeScalars, InterpolateAttributes, ArrayComponent, the input array from
 * SetInputArrayToProcess), so it can be used, and down-cast, wherever a vtkDiscreteFlyingEdges3D
 * is expected. RequestData runs Fleet's fleet::label_surfaces (fleet/label_surfaces.h), which
 * makes one pass over the volume for all the contour values (labels) instead of one pass each:
 *
 *  - the output is VTK's: per contour value, in the order given, that label's closed surface
 *    (the midpoint of every voxel edge with the label at one end only, VTK's triangles), float
 *    points, "Normals" and "Gradients" as VTK's discrete filter computes them, and the per-point
 *    label as the scalars, named and typed as the input's (unnamed when the input's is), written
 *    in place into the output arrays by the core; triangles with 32-bit connectivity when the
 *    point count fits;
 *  - a repeated contour value gives its surface once (VTK's filter would extract it twice);
 *    a value the array's type cannot hold exactly (2.5 on integer labels) gives an empty
 *    surface (VTK 9.1 gives a surface that belongs to no label);
 *  - the input's direction matrix is honoured (VTK 9.1 ignores it), and ArrayComponent too;
 *  - the SMP backend and thread count are chosen per filter (SetBackend, SetNumberOfThreads);
 *    the output is bitwise the same on every backend and thread count;
 *  - re-executing reuses the output arrays and the scratch memory (ReuseBuffers).
 *
 * InterpolateAttributes (off by default, as in VTK) interpolates every numeric point array of
 * the input but the labels onto each label's points, in the core (label_options::interpolate):
 * the mean of the edge's two ends, float for every type but double, as VTK's filter gives it.
 *
 * Progress events are sent between the core's passes, and AbortExecuteOn() stops the execution
 * before the next pass, leaving an empty output. Errors (no image input, no scalars, an unknown
 * array name, a component out of range, an unsupported array type, an image thinner than two
 * samples along an axis, an unknown backend) are reported with vtkErrorMacro and the request
 * fails, leaving an empty output.
 *
 * @sa vtkDiscreteFlyingEdges3D vtkDiscreteMarchingCubes vtkFleetFlyingEdges3D
 */
#ifndef vtkFleetDiscreteFlyingEdges3D_h
#define vtkFleetDiscreteFlyingEdges3D_h

#include <vtkDiscreteFlyingEdges3D.h>

#include <memory>
#include <string>

class vtkFleetDiscreteFlyingEdges3D : public vtkDiscreteFlyingEdges3D {
public:
  static vtkFleetDiscreteFlyingEdges3D* New();
  vtkTypeMacro(vtkFleetDiscreteFlyingEdges3D, vtkDiscreteFlyingEdges3D);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  /**
   * SMP backend: "sequential", "openmp" or "tbb" (those compiled in), or nullptr, "" or
   * "default" for the process-wide default (fleet::smp::current_backend(), $FLEET_BACKEND). An
   * unknown name is reported with vtkErrorMacro and leaves the setting unchanged.
   */
  void SetBackend(const char* name);
  const char* GetBackend() const { return this->Backend.c_str(); }

  /**
   * Threads for this filter's execution; 0 (the default) uses the process-wide setting
   * ($FLEET_NUM_THREADS or the hardware's).
   */
  vtkSetClampMacro(NumberOfThreads, int, 0, 1024);
  vtkGetMacro(NumberOfThreads, int);

  /**
   * When on (the default), the output arrays and scratch memory are kept and reused on the next
   * execution. Off frees them after each execution (lower memory, slower re-execution).
   */
  vtkSetMacro(ReuseBuffers, bool);
  vtkGetMacro(ReuseBuffers, bool);
  vtkBooleanMacro(ReuseBuffers, bool);

  /**
   * Off (the default): VTK's output, one closed surface per contour value. On: the
   * shared-boundary form (fleet::label_options::shared_boundaries), as vtkSurfaceNets3D gives
   * it: every boundary face between two different values, one of them a contour value, once,
   * with the 2-component cell scalars "BoundaryLabels" (the input's type) holding the values on
   * its two sides, the larger first, the triangle's normal pointing out of the larger; points
   * shared; no point scalars. InterpolateAttributes is ignored in this form (a warning).
   */
  vtkSetMacro(SharedBoundaries, bool);
  vtkGetMacro(SharedBoundaries, bool);
  vtkBooleanMacro(SharedBoundaries, bool);

  /** Wall time of the last execution's core (seconds; 0 after a VTK execution). */
  vtkGetMacro(LastExecutionTime, double);

protected:
  vtkFleetDiscreteFlyingEdges3D();
  ~vtkFleetDiscreteFlyingEdges3D() override;

  int RequestData(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;

  std::string Backend;
  int NumberOfThreads = 0;
  bool ReuseBuffers = true;
  bool SharedBoundaries = false;
  double LastExecutionTime = 0.0;

private:
  struct Internals;
  std::unique_ptr<Internals> Impl;

  vtkFleetDiscreteFlyingEdges3D(const vtkFleetDiscreteFlyingEdges3D&) = delete;
  void operator=(const vtkFleetDiscreteFlyingEdges3D&) = delete;
};

#endif
