// Uses the installed fleet::vtk where a vtkFlyingEdges3D stood, in a VTK pipeline.
#include <cstdio>

#include <vtkFlyingEdges3D.h>
#include <vtkImageData.h>
#include <vtkNew.h>
#include <vtkPolyData.h>
#include <vtkRTAnalyticSource.h>
#include <vtkSmartPointer.h>

#include <fleet/vtk/vtkFleetFlyingEdges3D.h>

int main() {
  vtkNew<vtkRTAnalyticSource> source;
  source->SetWholeExtent(-20, 20, -20, 20, -20, 20);
  vtkSmartPointer<vtkFlyingEdges3D> filter = vtkSmartPointer<vtkFleetFlyingEdges3D>::New();
  filter->SetInputConnection(source->GetOutputPort());
  filter->SetValue(0, 150.0);
  filter->Update();
  vtkNew<vtkFlyingEdges3D> reference;
  reference->SetInputConnection(source->GetOutputPort());
  reference->SetValue(0, 150.0);
  reference->Update();
  const long a = long(filter->GetOutput()->GetNumberOfCells());
  const long b = long(reference->GetOutput()->GetNumberOfCells());
  std::printf("consumer_vtk: %s gave %ld triangles, vtkFlyingEdges3D %ld\n", filter->GetClassName(), a, b);
  return a > 0 && a == b ? 0 : 1;
}
