/**
 * @class   vtkFleetFlyingEdges2D
 * @brief   Fleet's Flying Edges contour-line filter: a drop-in, faster vtkFlyingEdges2D
 *
 * vtkFleetFlyingEdges2D derives from vtkFlyingEdges2D and keeps its public interface, defaults
 * and output (points as float, line segments that share their points, and, with ComputeScalars
 * on, a per-point scalar array of the input scalars' name and type set as the active scalars), so
 * it can be used, and down-cast, wherever a vtkFlyingEdges2D is expected. RequestData runs
 * Fleet's 2D core (fleet/flying_edges_2d.h) instead of VTK's algorithm:
 *
 *  - the output vtkPolyData is filled in place by the core, with no copy, and its arrays and the
 *    core's scratch memory are reused on the next execution (ReuseBuffers), as in
 *    vtkFleetFlyingEdges3D, and marked modified by every execution that writes them;
 *  - the SMP backend and thread count are chosen per filter (SetBackend, SetNumberOfThreads);
 *  - images in the XZ and YZ planes get their points in that plane (vtkFlyingEdges2D 9.1 writes
 *    them into the XY plane), the image's direction matrix is applied, and unsigned and 64-bit
 *    differences are taken in double (no wrap-around).
 *
 * Progress events are sent between the core's passes; AbortExecuteOn() stops the execution
 * before the next pass, leaving an empty output.
 *
 * Errors (no image input, no scalars, a component out of range, an unsupported array type, an
 * unknown backend, an image that is not one sample thick along exactly one axis) are reported
 * with vtkErrorMacro and the request fails, leaving an empty output.
 *
 * @sa vtkFlyingEdges2D vtkMarchingSquares vtkFleetFlyingEdges3D
 * Schroeder, Maynard, Geveci, "Flying Edges: A High-Performance Scalable Isosurface Algorithm",
 * IEEE LDAV 2015.
 */
#ifndef vtkFleetFlyingEdges2D_h
#define vtkFleetFlyingEdges2D_h

#include <vtkFlyingEdges2D.h>

#include <memory>
#include <string>

class vtkFleetFlyingEdges2D : public vtkFlyingEdges2D {
public:
  static vtkFleetFlyingEdges2D* New();
  vtkTypeMacro(vtkFleetFlyingEdges2D, vtkFlyingEdges2D);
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
  vtkFleetFlyingEdges2D();
  ~vtkFleetFlyingEdges2D() override;

  int RequestData(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;

  std::string Backend;
  int NumberOfThreads = 0;
  bool ReuseBuffers = true;
  double LastExecutionTime = 0.0;

private:
  struct Internals;
  std::unique_ptr<Internals> Impl;

  vtkFleetFlyingEdges2D(const vtkFleetFlyingEdges2D&) = delete;
  void operator=(const vtkFleetFlyingEdges2D&) = delete;
};

#endif
