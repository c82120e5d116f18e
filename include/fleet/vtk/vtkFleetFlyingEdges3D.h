/**
 * @class   vtkFleetFlyingEdges3D
 * @brief   Fleet's Flying Edges isosurface filter: a drop-in, faster vtkFlyingEdges3D
 *
 * vtkFleetFlyingEdges3D derives from vtkFlyingEdges3D and keeps its whole public interface,
 * defaults and output (points as float, "Normals", "Gradients" as the point vectors, the input
 * scalars' name and type for the per-point contour value, interpolated point arrays, integer
 * arrays promoted to float), so it can be used, and down-cast, wherever a vtkFlyingEdges3D is
 * expected. RequestData runs Fleet's core (fleet/flying_edges.h) instead of VTK's algorithm:
 *
 *  - the output vtkPolyData is filled in place by the core, with no copy: points, normals,
 *    gradients and scalars are written straight into the output arrays, and triangles into a
 *    vtkCellArray with 32-bit connectivity when the point count fits (64-bit otherwise);
 *  - re-executing on an input of the same size (a new contour value, say) reuses the output
 *    arrays and the core's scratch memory instead of reallocating them, as long as nothing else
 *    holds a reference to those arrays; fresh large buffers are huge-page advised;
 *  - the SMP backend and thread count are chosen per filter (SetBackend, SetNumberOfThreads);
 *  - ArrayComponent is honoured (vtkFlyingEdges3D 9.1 ignores it), and unsigned and 64-bit
 *    differences are taken in double (vtkFlyingEdges3D 9.1 wraps around on uint32 data);
 *  - triangles are the same polygons as vtkMarchingCubes cuts every cell into, but a polygon
 *    of four or more vertices may be split along other diagonals.
 *
 * An input one sample thick along one axis (a single slice) gives that slice's contour lines
 * through Fleet's 2D core, as vtkContourFilter does (vtkFlyingEdges3D 9.1 fails on it): line
 * segments with the per-point scalars, no normals or gradients. An image with fewer than two
 * axes of two samples or more has no cells: an empty output and a warning.
 *
 * Progress events are sent between the core's passes, and AbortExecuteOn() (from a progress
 * observer, say) stops the execution before the next pass, leaving an empty output.
 *
 * Errors (no image input, no scalars, a component out of range, an unsupported array type, an
 * unknown backend) are reported with vtkErrorMacro and the request
 * fails, leaving an empty output.
 *
 * @sa vtkFlyingEdges3D vtkMarchingCubes
 * Schroeder, Maynard, Geveci, "Flying Edges: A High-Performance Scalable Isosurface Algorithm",
 * IEEE LDAV 2015.
 */
#ifndef vtkFleetFlyingEdges3D_h
#define vtkFleetFlyingEdges3D_h

#include <vtkFlyingEdges3D.h>

#include <memory>
#include <string>

class vtkFleetFlyingEdges3D : public vtkFlyingEdges3D {
public:
  static vtkFleetFlyingEdges3D* New();
  vtkTypeMacro(vtkFleetFlyingEdges3D, vtkFlyingEdges3D);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  /**
   * SMP backend: "sequential", "openmp" or "tbb" (those compiled in), or nullptr / "" for the
   * process-wide default (fleet::smp::current_backend(), $FLEET_BACKEND). An unknown name is
   * reported with vtkErrorMacro and leaves the setting unchanged.
   */
  void SetBackend(const char* name);
  const char* GetBackend() const { return this->Backend.c_str(); }

  /**
   * Threads for this filter's execution; 0 (the default) uses the process-wide setting
   * ($FLEET_NUM_THREADS or the hardware's). Negative values are clamped to 0.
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

  /** Wall time of the last execution's core (seconds). */
  vtkGetMacro(LastExecutionTime, double);

protected:
  vtkFleetFlyingEdges3D();
  ~vtkFleetFlyingEdges3D() override;

  int RequestData(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;

  std::string Backend;
  int NumberOfThreads = 0;
  bool ReuseBuffers = true;
  double LastExecutionTime = 0.0;

private:
  struct Internals;
  std::unique_ptr<Internals> Impl;

  vtkFleetFlyingEdges3D(const vtkFleetFlyingEdges3D&) = delete;
  void operator=(const vtkFleetFlyingEdges3D&) = delete;
};

#endif
