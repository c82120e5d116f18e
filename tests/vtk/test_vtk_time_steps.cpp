// vtkFleetFlyingEdges3D in a time-aware VTK pipeline: a source that advertises TIME_STEPS and
// answers UPDATE_TIME_STEP (as VTK's series readers do), played through the filter out of
// order, each step against vtkFlyingEdges3D on the same step; the output is stamped with the
// step's time. The source either makes a new array per step or refills the same one in place
// (as a reader that reuses its output does): nothing the filter keeps between executions (its
// buffers, the row min/max metadata built on re-execution) may carry one step into the next.
#include <gtest/gtest.h>

#include <vtkFlyingEdges3D.h>
#include <vtkFloatArray.h>
#include <vtkImageAlgorithm.h>
#include <vtkImageData.h>
#include <vtkInformation.h>
#include <vtkInformationVector.h>
#include <vtkNew.h>
#include <vtkObjectFactory.h>
#include <vtkPointData.h>
#include <vtkPolyData.h>
#include <vtkSmartPointer.h>
#include <vtkStreamingDemandDrivenPipeline.h>

#include <cmath>
#include <string>

#include "fleet/vtk/vtkFleetFlyingEdges3D.h"
#include "support/triangle_compare.h"
#include "support/vtk_filter_checks.h"
#include "support/vtk_mesh.h"
#include "support/vtk_sequential.h"

namespace {

constexpr int kExtent[6] = {0, 39, 0, 35, 0, 31};

/// A ball whose centre moves with time: the distance to (12 + 4 t, 18, 16), four time steps.
class time_source : public vtkImageAlgorithm {
public:
  static time_source* New();
  vtkTypeMacro(time_source, vtkImageAlgorithm);
  bool refill_in_place = false;

protected:
  time_source() { this->SetNumberOfInputPorts(0); }

  int RequestInformation(vtkInformation*, vtkInformationVector**,
                         vtkInformationVector* out) override {
    vtkInformation* info = out->GetInformationObject(0);
    info->Set(vtkStreamingDemandDrivenPipeline::WHOLE_EXTENT(), kExtent, 6);
    const double steps[4] = {0.0, 1.0, 2.0, 3.0}, range[2] = {0.0, 3.0};
    info->Set(vtkStreamingDemandDrivenPipeline::TIME_STEPS(), steps, 4);
    info->Set(vtkStreamingDemandDrivenPipeline::TIME_RANGE(), range, 2);
    vtkDataObject::SetPointDataActiveScalarInfo(info, VTK_FLOAT, 1);
    return 1;
  }

  int RequestData(vtkInformation*, vtkInformationVector**, vtkInformationVector* out) override {
    vtkInformation* info = out->GetInformationObject(0);
    const double t = info->Has(vtkStreamingDemandDrivenPipeline::UPDATE_TIME_STEP())
                         ? info->Get(vtkStreamingDemandDrivenPipeline::UPDATE_TIME_STEP())
                         : 0.0;
    vtkImageData* img = vtkImageData::GetData(info);
    img->SetExtent(const_cast<int*>(kExtent));
    vtkSmartPointer<vtkFloatArray> a = vtkFloatArray::SafeDownCast(img->GetPointData()->GetScalars());
    if (!this->refill_in_place || !a) {
      a = vtkSmartPointer<vtkFloatArray>::New();
      a->SetName("distance");
      a->SetNumberOfTuples(vtkIdType(40) * 36 * 32);
    }
    vtkIdType n = 0;
    for (int k = 0; k < 32; ++k)
      for (int j = 0; j < 36; ++j)
        for (int i = 0; i < 40; ++i, ++n)
          a->SetValue(n, float(std::sqrt((i - 12 - 4 * t) * (i - 12 - 4 * t) +
                                         (j - 18.0) * (j - 18.0) + (k - 16.0) * (k - 16.0))));
    a->Modified();
    img->GetPointData()->SetScalars(a);
    img->GetInformation()->Set(vtkDataObject::DATA_TIME_STEP(), t);
    return 1;
  }
};
vtkStandardNewMacro(time_source);

void play(bool refill_in_place) {
  vtkNew<time_source> fleet_source, vtk_source;
  fleet_source->refill_in_place = refill_in_place;
  vtkNew<vtkFleetFlyingEdges3D> fleet;
  fleet->SetInputConnection(fleet_source->GetOutputPort());
  fleet->SetValue(0, 7.3);
  vtkNew<vtkFlyingEdges3D> vtk;
  vtk->SetInputConnection(vtk_source->GetOutputPort());
  vtk->SetValue(0, 7.3);
  // Out of order, with repeats: a repeat builds the row min/max metadata, the next step must
  // not use it.
  for (const double t : {2.0, 2.0, 0.0, 0.0, 3.0, 1.0, 1.0, 2.0}) {
    const std::string what = std::string(refill_in_place ? "refilled" : "new") + " array, t=" +
                             std::to_string(t);
    ASSERT_TRUE(fleet->UpdateTimeStep(t)) << what;
    ASSERT_TRUE(vtk->UpdateTimeStep(t)) << what;
    vtkPolyData* got = fleet->GetOutput();
    vtkPolyData* want = vtk->GetOutput();
    ASSERT_GT(want->GetNumberOfCells(), 1000) << what;
    EXPECT_EQ(got->GetNumberOfPoints(), want->GetNumberOfPoints()) << what;
    EXPECT_EQ(got->GetNumberOfCells(), want->GetNumberOfCells()) << what;
    const auto diff = fleet::test::compare_triangles(
        fleet::test::to_plain(got), fleet::test::to_plain(want),
        fleet::test::transform_of(vtkImageData::SafeDownCast(fleet_source->GetOutputDataObject(0))));
    EXPECT_TRUE(diff.same()) << what << ": " << diff.example;
    ASSERT_TRUE(got->GetInformation()->Has(vtkDataObject::DATA_TIME_STEP())) << what;
    EXPECT_EQ(got->GetInformation()->Get(vtkDataObject::DATA_TIME_STEP()), t) << what;
  }
}

TEST(VtkTimeSteps, EachStepOfANewArrayIsThatStepsSurface) { play(false); }

TEST(VtkTimeSteps, EachStepOfAnArrayRefilledInPlaceIsThatStepsSurface) { play(true); }

}  // namespace
