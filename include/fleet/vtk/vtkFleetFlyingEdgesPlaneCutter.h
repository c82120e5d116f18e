/**
 * @class   vtkFleetFlyingEdgesPlaneCutter
 * @brief   Fleet's plane cutter: a drop-in, faster vtkFlyingEdgesPlaneCutter
 *
 * vtkFleetFlyingEdgesPlaneCutter derives from vtkFlyingEdgesPlaneCutter and keeps its whole
 * public interface and defaults (SetPlane, ComputeNormals off, InterpolateAttributes off,
 * ArrayComponent 0) and its output: float points, triangles, the input scalars interpolated
 * onto the cut (same name and type, the active scalars), "Normals" (the plane normal, negated)
 * when asked, and with InterpolateAttributes every other numeric point array interpolated
 * (integer arrays promoted to float). The triangles are vtkFlyingEdgesPlaneCutter's, plane for
 * plane, degenerate planes included (fleet/plane_cut.h). RequestData runs Fleet's core
 * (fleet::cut_plane) instead of VTK's algorithm: only the rows the plane can reach are visited,
 * so a cut costs time in proportion to its area, not to the volume; the output vtkPolyData is
 * filled in place and its arrays reused on the next execution (a moving plane).
 *
 * Differences where VTK 9.1 is inexact: ArrayComponent picks the interpolated component
 * (vtkFlyingEdgesPlaneCutter 9.1 always interpolates component 0), unsigned samples are
 * subtracted in double (VTK wraps around on boundary edges), and the normals are the unit world
 * plane normal on every point (VTK's are the normal mapped to index space on interior points).
 *
 * Fleet's settings as on vtkFleetFlyingEdges3D: SetBackend, SetNumberOfThreads,
 * SetReuseBuffers; and SetSampleRate(k): a coarse cut through every k-th sample (a strided view
 * of the same samples, as vtkExtractVOI with that rate followed by vtkFlyingEdgesPlaneCutter),
 * for a plane that moves faster than a full cut.
 *
 * Progress events are sent between the core's passes; AbortExecuteOn() stops the execution,
 * leaving an empty output. Errors (no image input, no scalars, a component out of range, a zero
 * or non-finite plane, an image one sample thick, a sample rate that leaves fewer than 2
 * samples) are reported with vtkErrorMacro and the request fails, leaving an empty output.
 *
 * @sa vtkFlyingEdgesPlaneCutter vtkCutter vtkFleetFlyingEdges3D
 */
#ifndef vtkFleetFlyingEdgesPlaneCutter_h
#define vtkFleetFlyingEdgesPlaneCutter_h

#include <vtkFlyingEdgesPlaneCutter.h>

#include <memory>
#include <string>

class vtkFleetFlyingEdgesPlaneCutter : public vtkFlyingEdgesPlaneCutter {
public:
  static vtkFleetFlyingEdgesPlaneCutter* New();
  vtkTypeMacro(vtkFleetFlyingEdgesPlaneCutter, vtkFlyingEdgesPlaneCutter);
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

  /** When on (the default), the output arrays and scratch memory are reused by the next cut. */
  vtkSetMacro(ReuseBuffers, bool);
  vtkGetMacro(ReuseBuffers, bool);
  vtkBooleanMacro(ReuseBuffers, bool);

  /**
   * Cut through every k-th sample along each axis (default 1, 1, 1: full resolution); factors
   * below 1 are taken as 1. A factor that leaves an axis with fewer than 2 samples is an error
   * at execution.
   */
  void SetSampleRate(int i, int j, int k);
  void SetSampleRate(const int rate[3]) { this->SetSampleRate(rate[0], rate[1], rate[2]); }
  /** The same factor on every axis. */
  void SetSampleRate(int k) { this->SetSampleRate(k, k, k); }
  vtkGetVector3Macro(SampleRate, int);

  /** Wall time of the last execution's core (seconds). */
  vtkGetMacro(LastExecutionTime, double);
  /** Cells the last cut crossed (those that gave triangles). */
  vtkGetMacro(LastCutCells, vtkIdType);

protected:
  vtkFleetFlyingEdgesPlaneCutter();
  ~vtkFleetFlyingEdgesPlaneCutter() override;

  int RequestData(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;

  std::string Backend;
  int NumberOfThreads = 0;
  bool ReuseBuffers = true;
  int SampleRate[3] = {1, 1, 1};
  double LastExecutionTime = 0.0;
  vtkIdType LastCutCells = 0;

private:
  struct Internals;
  std::unique_ptr<Internals> Impl;

  vtkFleetFlyingEdgesPlaneCutter(const vtkFleetFlyingEdgesPlaneCutter&) = delete;
  void operator=(const vtkFleetFlyingEdgesPlaneCutter&) = delete;
};

#endif
