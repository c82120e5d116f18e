/**
 * @class   vtkFleetLowResInteraction
 * @brief   low resolution while the user interacts, full resolution after
 *
 * Follows VTK's interaction idiom: observe any object that sends StartInteractionEvent and
 * EndInteractionEvent (a vtkSliderWidget or another vtkAbstractWidget, an interactor style, a
 * vtk3DWidget) with Observe(); between the two events the filter runs at
 * InteractiveSampleRate, and after EndInteractionEvent it goes back to StillSampleRate (1, full
 * resolution, by default). The helper only sets the filter's sample rate (which marks it
 * modified); the next render, which the widget or the interactor style triggers anyway, updates
 * the pipeline.
 *
 * With a frame budget (SetFrameBudget(0.0111) for 90 fps) the interactive factor adapts: after
 * each interactive execution the filter's own timing (LastExecutionTime) is compared with the
 * budget, and the factor is doubled (up to MaximumSampleRate) when the execution did not fit, or
 * halved (down to 2) when the finer level, about eight times the work, is predicted to fit.
 * GetInteractiveSampleRate() reports the factor in use.
 *
 * @sa vtkFleetFlyingEdges3D::SetSampleRate, fleet::progressive_contour (fleet/interactive.h) for
 * a progressive, background-threaded session without VTK.
 */
#ifndef vtkFleetLowResInteraction_h
#define vtkFleetLowResInteraction_h

#include <vtkObject.h>
#include <vtkSmartPointer.h>
#include <vtkWeakPointer.h>

#include <vector>

class vtkFleetFlyingEdges3D;

class vtkFleetLowResInteraction : public vtkObject {
public:
  static vtkFleetLowResInteraction* New();
  vtkTypeMacro(vtkFleetLowResInteraction, vtkObject);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  /** The filter whose sample rate is switched (held by reference). */
  void SetFilter(vtkFleetFlyingEdges3D* filter);
  vtkFleetFlyingEdges3D* GetFilter();

  /** The factor between Start- and EndInteractionEvent (default 4, clamped to [1, 64]). */
  vtkSetClampMacro(InteractiveSampleRate, int, 1, 64);
  vtkGetMacro(InteractiveSampleRate, int);
  /** The factor otherwise (default 1: full resolution). */
  vtkSetClampMacro(StillSampleRate, int, 1, 64);
  vtkGetMacro(StillSampleRate, int);
  /** Seconds an interactive execution may take; 0 (the default) keeps the factor fixed. */
  vtkSetClampMacro(FrameBudget, double, 0.0, 1.0e6);
  vtkGetMacro(FrameBudget, double);
  /** The coarsest factor the frame budget may choose (default 8). */
  vtkSetClampMacro(MaximumSampleRate, int, 2, 64);
  vtkGetMacro(MaximumSampleRate, int);

  /**
   * Adds observers for StartInteractionEvent and EndInteractionEvent on @p source (any number of
   * sources). The observers are removed by StopObserving() or when this object is deleted.
   */
  void Observe(vtkObject* source);
  void StopObserving();

  /** What the observers call; may also be called directly. */
  void StartInteraction();
  void EndInteraction();
  vtkGetMacro(Interacting, bool);

protected:
  vtkFleetLowResInteraction();
  ~vtkFleetLowResInteraction() override;

  void AfterExecution();  // the filter's EndEvent: adapt the factor to the frame budget

  int InteractiveSampleRate = 4;
  int StillSampleRate = 1;
  double FrameBudget = 0.0;
  int MaximumSampleRate = 8;
  bool Interacting = false;

private:
  vtkSmartPointer<vtkFleetFlyingEdges3D> Filter;
  unsigned long FilterObserver = 0;
  struct Observation {
    vtkWeakPointer<vtkObject> source;
    unsigned long start, end;
  };
  std::vector<Observation> Observations;

  vtkFleetLowResInteraction(const vtkFleetLowResInteraction&) = delete;
  void operator=(const vtkFleetLowResInteraction&) = delete;
};

#endif
