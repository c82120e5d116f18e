/**
 * @class   vtkFleetDiscreteFlyingEdges2D
 * @brief   Fleet's label-image contour lines: a drop-in vtkDiscreteFlyingEdges2D
 *
 * vtkFleetDiscreteFlyingEdges2D derives from vtkDiscreteFlyingEdges2D and keeps its public
 * interface and defaults (SetValue, GenerateValues, SetNumberOfContours, ComputeScalars,
 * ArrayComponent, the input array from SetInputArrayToProcess), so it can be used, and
 * down-cast, wherever a vtkDiscreteFlyingEdges2D is expected. RequestData runs Fleet's
 * fleet::label_contours_2d (fleet/label_surfaces.h), one pass over the image for all the contour
 * values (labels) instead of one pass each:
 *
 *  - the output is VTK's: per contour value, in the order given, the label's contour lines (line
 *    segments between pixel-edge midpoints, VTK's marching-squares cases), float points shared
 *    by the label's segments, and, with ComputeScalars on, the label as the point scalars, named
 *    and typed as the input's, written in place by the core;
 *  - a repeated contour value gives its lines once; a value the array's type cannot hold
 *    exactly gives none;
 *  - images in the XZ and YZ planes get their points in that plane and the direction matrix is
 *    applied (as vtkFleetFlyingEdges2D);
 *  - the SMP backend and thread count are chosen per filter (SetBackend, SetNumberOfThreads);
 *    the output is bitwise the same on every backend and thread count; the output arrays and
 *    scratch memory are reused between executions (ReuseBuffers).
 *
 * Errors (no image input, no scalars, a component out of range, an unsupported array type, an
 * image that is not one sample thick along exactly one axis, an unknown backend) are reported
 * with vtkErrorMacro and the request fails, leaving an empty output; AbortExecuteOn() stops the
 * execution before the core's next pass, leaving an empty output.
 *
 * @sa vtkDiscreteFlyingEdges2D vtkFleetDiscreteFlyingEdges3D vtkFleetFlyingEdges2D
 */
#ifndef vtkFleetDiscreteFlyingEdges2D_h
#define vtkFleetDiscreteFlyingEdges2D_h

#include <vtkDiscreteFlyingEdges2D.h>

#include <memory>
#include <string>

class vtkFleetDiscreteFlyingEdges2D : public vtkDiscreteFlyingEdges2D {
public:
  static vtkFleetDiscreteFlyingEdges2D* New();
  vtkTypeMacro(vtkFleetDiscreteFlyingEdges2D, vtkDiscreteFlyingEdges2D);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  /**
   * SMP backend: "sequential", "openmp" or "tbb" (those compiled in), or nullptr, "" or
   * "default" for the process-wide default. An unknown name is reported with vtkErrorMacro and
   * leaves the setting unchanged.
   */
  void SetBackend(const char* name);
  const char* GetBackend() const { return this->Backend.c_str(); }

  /** Threads for this filter's execution; 0 (the default) uses the process-wide setting. */
  vtkSetClampMacro(NumberOfThreads, int, 0, 1024);
  vtkGetMacro(NumberOfThreads, int);

  /** Keep (the default) and reuse the output arrays and scratch memory between executions. */
  vtkSetMacro(ReuseBuffers, bool);
  vtkGetMacro(ReuseBuffers, bool);
  vtkBooleanMacro(ReuseBuffers, bool);

  /** Wall time of the last execution's core (seconds). */
  vtkGetMacro(LastExecutionTime, double);

protected:
  vtkFleetDiscreteFlyingEdges2D();
  ~vtkFleetDiscreteFlyingEdges2D() override;

  int RequestData(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;

  std::string Backend;
  int NumberOfThreads = 0;
  bool ReuseBuffers = true;
  double LastExecutionTime = 0.0;

private:
  struct Internals;
  std::unique_ptr<Internals> Impl;

  vtkFleetDiscreteFlyingEdges2D(const vtkFleetDiscreteFlyingEdges2D&) = delete;
  void operator=(const vtkFleetDiscreteFlyingEdges2D&) = delete;
};

#endif
