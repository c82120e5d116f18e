// vtkFleetLowResInteraction: switches vtkFleetFlyingEdges3D's sample rate on VTK's interaction
// events, and adapts the interactive factor to a frame budget.
#include "fleet/vtk/vtkFleetLowResInteraction.h"

#include <vtkCommand.h>
#include <vtkObjectFactory.h>

#include <algorithm>

#include "fleet/vtk/vtkFleetFlyingEdges3D.h"

vtkStandardNewMacro(vtkFleetLowResInteraction);

vtkFleetLowResInteraction::vtkFleetLowResInteraction() = default;

vtkFleetLowResInteraction::~vtkFleetLowResInteraction() {
  this->StopObserving();
  this->SetFilter(nullptr);
}

void vtkFleetLowResInteraction::SetFilter(vtkFleetFlyingEdges3D* filter) {
  if (filter == this->Filter) return;
  if (this->Filter && this->FilterObserver) this->Filter->RemoveObserver(this->FilterObserver);
  this->FilterObserver = 0;
  this->Filter = filter;
  if (filter) {
    this->FilterObserver =
        filter->AddObserver(vtkCommand::EndEvent, this, &vtkFleetLowResInteraction::AfterExecution);
    filter->SetSampleRate(this->Interacting ? this->InteractiveSampleRate : this->StillSampleRate);
  }
  this->Modified();
}

vtkFleetFlyingEdges3D* vtkFleetLowResInteraction::GetFilter() { return this->Filter; }

void vtkFleetLowResInteraction::Observe(vtkObject* source) {
  if (!source) return;
  Observation o;
  o.source = source;
  // A high priority: the rate is set before other observers of the same event render.
  o.start = source->AddObserver(vtkCommand::StartInteractionEvent, this,
                                &vtkFleetLowResInteraction::StartInteraction, 10.0f);
  o.end = source->AddObserver(vtkCommand::EndInteractionEvent, this,
                              &vtkFleetLowResInteraction::EndInteraction, 10.0f);
  this->Observations.push_back(o);
}

void vtkFleetLowResInteraction::StopObserving() {
  for (Observation& o : this->Observations)
    if (vtkObject* s = o.source) {
      s->RemoveObserver(o.start);
      s->RemoveObserver(o.end);
    }
  this->Observations.clear();
}

void vtkFleetLowResInteraction::StartInteraction() {
  this->Interacting = true;
  if (this->Filter) this->Filter->SetSampleRate(this->InteractiveSampleRate);
}

void vtkFleetLowResInteraction::EndInteraction() {
  this->Interacting = false;
  if (this->Filter) this->Filter->SetSampleRate(this->StillSampleRate);
}

void vtkFleetLowResInteraction::AfterExecution() {
  if (!this->Interacting || this->FrameBudget <= 0.0 || !this->Filter) return;
  const double t = this->Filter->GetLastExecutionTime();
  int k = this->InteractiveSampleRate;
  if (t > this->FrameBudget)
    k = std::min(this->MaximumSampleRate, 2 * k);
  else if (k > 2 && 8.0 * t < this->FrameBudget)  // half the factor: about 8 times the samples
    k /= 2;
  if (k != this->InteractiveSampleRate) {
    this->InteractiveSampleRate = k;
    // Takes effect at the next execution (this one has finished; no re-execution from here).
    this->Filter->SetSampleRate(k);
  }
}

void vtkFleetLowResInteraction::PrintSelf(ostream& os, vtkIndent indent) {
  this->Superclass::PrintSelf(os, indent);
  os << indent << "InteractiveSampleRate: " << this->InteractiveSampleRate << "\n";
  os << indent << "StillSampleRate: " << this->StillSampleRate << "\n";
  os << indent << "FrameBudget: " << this->FrameBudget << "\n";
  os << indent << "MaximumSampleRate: " << this->MaximumSampleRate << "\n";
  os << indent << "Interacting: " << (this->Interacting ? "yes" : "no") << "\n";
  os << indent << "Filter: " << static_cast<void*>(this->Filter.Get()) << "\n";
}
