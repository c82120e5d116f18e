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
 *    vtkCellArray with 32-bit connectivity when the point count fits (64-bit otherwise); every
 *    array an execution writes is marked modified, so that GetRange(), writers and mappers see
 *    its new values; the scalars array is unnamed when the input's is, as in VTK;
 *  - re-executing on an input of the same size (a new contour value, say) reuses the output
 *    arrays and the core's scratch memory instead of reallocating them, as long as nothing else
 *    holds a reference to those arrays; fresh large buffers are huge-page advised;
 *  - the SMP backend and thread count are chosen per filter (SetBackend, SetNumberOfThreads);
 *  - ArrayComponent is honoured (vtkFlyingEdges3D 9.1 ignores it), and unsigned and 64-bit
 *    differences are taken in double (vtkFlyingEdges3D 9.1 wraps around on uint32 data);
 *  - the triangles are vtkMarchingCubes' and vtkFlyingEdges3D's own, case for case (the core's
 *    table is generated from vtkMarchingCubesTriangleCases).
 *
 * Low resolution: SetSampleRate(k) (or one factor per axis) contours every k-th sample in
 * place, giving directly, triangle for triangle, the surface that vtkExtractVOI with that sample
 * rate followed by vtkFlyingEdges3D gives, with no separate filter and no copy;
 * SetSampleModeToAveraged() contours the mean of each k-block instead (a box-filtered level kept
 * by the filter while the input does not change; fleet/interactive.h). A sample rate of 1, the
 * default, is full resolution. vtkFleetLowResInteraction switches the rate on VTK's
 * StartInteractionEvent / EndInteractionEvent.
 *
 * Re-executing on an unchanged input (a new contour value, an iso-value slider) builds per-row
 * min/max metadata on the second execution and uses it from then on, so that rows that cannot
 * hold the surface are skipped without being read.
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

#define VTK_FLEET_SAMPLE_STRIDED 0
#define VTK_FLEET_SAMPLE_AVERAGED 1

#include <memory>
#include <string>

class vtkFleetFlyingEdges3D : public vtkFlyingEdges3D {
public:
  static vtkFleetFlyingEdges3D* New();
  vtkTypeMacro(vtkFleetFlyingEdges3D, vtkFlyingEdges3D);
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

  /**
   * Downsampling factor along each axis (default 1, 1, 1: full resolution). Factors below 1 are
   * taken as 1. A factor that leaves an axis with fewer than 2 samples is an error at execution.
   */
  void SetSampleRate(int i, int j, int k);
  void SetSampleRate(const int rate[3]) { this->SetSampleRate(rate[0], rate[1], rate[2]); }
  /** The same factor on every axis. */
  void SetSampleRate(int k) { this->SetSampleRate(k, k, k); }
  vtkGetVector3Macro(SampleRate, int);

  /**
   * How a sample rate other than 1 downsamples: VTK_FLEET_SAMPLE_STRIDED (0, the default: every
   * k-th sample, as vtkExtractVOI) or VTK_FLEET_SAMPLE_AVERAGED (1: the mean of each k-block,
   * placed at the block's centre; interpolated attributes are then not produced).
   */
  vtkSetClampMacro(SampleMode, int, 0, 1);
  vtkGetMacro(SampleMode, int);
  void SetSampleModeToStrided() { this->SetSampleMode(0); }
  void SetSampleModeToAveraged() { this->SetSampleMode(1); }

  /** Rows of x-samples that the last execution skipped thanks to the row min/max metadata. */
  vtkGetMacro(LastRowsSkipped, vtkIdType);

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
  int SampleRate[3] = {1, 1, 1};
  int SampleMode = 0;
  vtkIdType LastRowsSkipped = 0;

private:
  struct Internals;
  std::unique_ptr<Internals> Impl;

  vtkFleetFlyingEdges3D(const vtkFleetFlyingEdges3D&) = delete;
  void operator=(const vtkFleetFlyingEdges3D&) = delete;
};

#endif
