// SPDX-License-Identifier: BSD-3-Clause
// A plain VTK application (no ParaView library linked): renders VTK's wavelet with
// vtkOctreeVolumeMapper in an off-screen vtkRenderWindow, in each compositing mode, and checks
// that the volume shows, that an unchanged frame comes from the cache, and that no error (OpenGL
// errors included) was logged.
#include "vtkCamera.h"
#include "vtkColorTransferFunction.h"
#include "vtkCommand.h"
#include "vtkNew.h"
#include "vtkOctreeVolumeMapper.h"
#include "vtkOutputWindow.h"
#include "vtkPiecewiseFunction.h"
#include "vtkRTAnalyticSource.h"
#include "vtkRenderWindow.h"
#include "vtkRenderer.h"
#include "vtkUnsignedCharArray.h"
#include "vtkVolume.h"
#include "vtkVolumeProperty.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>

namespace
{
// Counts the errors and warnings VTK logs (they are still printed).
class MessageCounter : public vtkCommand
{
public:
  static MessageCounter* New() { return new MessageCounter; }
  void Execute(vtkObject*, unsigned long, void*) override { ++this->Count; }
  int Count = 0;
};

// Share of the pixels that differ from the background by more than 8 (of 255).
double VisibleShare(vtkRenderWindow* window, const double background[3])
{
  const int* size = window->GetSize();
  vtkNew<vtkUnsignedCharArray> pixels;
  window->GetPixelData(0, 0, size[0] - 1, size[1] - 1, 0, pixels);
  const vtkIdType n = vtkIdType(size[0]) * size[1];
  vtkIdType visible = 0;
  for (vtkIdType i = 0; i < n; ++i)
  {
    double d = 0;
    for (int c = 0; c < 3; ++c)
    {
      d = std::max(d, std::fabs(pixels->GetValue(3 * i + c) - 255 * background[c]));
    }
    visible += d > 8 ? 1 : 0;
  }
  return double(visible) / double(n);
}
} // namespace

int main()
{
  vtkNew<MessageCounter> messages;
  vtkOutputWindow::GetInstance()->AddObserver(vtkCommand::ErrorEvent, messages);
  vtkOutputWindow::GetInstance()->AddObserver(vtkCommand::WarningEvent, messages);

  vtkNew<vtkRTAnalyticSource> wavelet;
  wavelet->SetWholeExtent(-20, 20, -20, 20, -20, 20);
  vtkNew<vtkColorTransferFunction> color;
  color->AddRGBPoint(37, 0.1, 0.2, 0.9);
  color->AddRGBPoint(157, 0.3, 0.9, 0.4);
  color->AddRGBPoint(277, 1.0, 0.3, 0.1);
  vtkNew<vtkPiecewiseFunction> opacity;
  opacity->AddPoint(37, 0.0);
  opacity->AddPoint(110, 0.0);
  opacity->AddPoint(277, 0.4);
  vtkNew<vtkVolumeProperty> property;
  property->SetColor(color);
  property->SetScalarOpacity(opacity);
  property->SetInterpolationTypeToLinear();

  vtkNew<vtkOctreeVolumeMapper> mapper;
  mapper->SetInputConnection(wavelet->GetOutputPort());
  vtkNew<vtkVolume> volume;
  volume->SetMapper(mapper);
  volume->SetProperty(property);
  const double background[3] = { 0.1, 0.1, 0.15 };
  vtkNew<vtkRenderer> renderer;
  renderer->SetBackground(background[0], background[1], background[2]);
  renderer->AddVolume(volume);
  vtkNew<vtkRenderWindow> window;
  window->SetOffScreenRendering(1);
  window->SetMultiSamples(0);
  window->SetSize(200, 200);
  window->AddRenderer(renderer);
  renderer->ResetCamera();
  renderer->GetActiveCamera()->Azimuth(30);
  renderer->GetActiveCamera()->Elevation(20);
  renderer->ResetCameraClippingRange();

  int failures = 0;
  for (int mode : { vtkOctreeVolumeMapper::FrontToBack, vtkOctreeVolumeMapper::BackToFront,
         vtkOctreeVolumeMapper::FirstHit })
  {
    mapper->SetCompositingMode(mode);
    window->Render();
    const double share = VisibleShare(window, background);
    std::printf("mode %d: %.1f %% of the window shows the volume, %lld rays\n", mode, 100 * share,
      static_cast<long long>(mapper->GetLastRaysCast()));
    if (share < 0.2 || mapper->GetLastRaysCast() == 0)
    {
      std::printf("FAIL: mode %d draws no volume\n", mode);
      ++failures;
    }
    window->Render();
    if (!mapper->GetLastFrameWasCached())
    {
      std::printf("FAIL: mode %d: an unchanged frame was cast again\n", mode);
      ++failures;
    }
  }
  for (int s = 0; s < vtkOctreeVolumeMapper::GetNumberOfStages(); ++s)
  {
    std::printf("  stage %-17s %.2f ms\n", vtkOctreeVolumeMapper::GetStageName(s),
      1000 * mapper->GetLastStageTime(s));
  }
  if (messages->Count != 0)
  {
    std::printf("FAIL: %d errors or warnings logged\n", messages->Count);
    ++failures;
  }
  std::printf(failures ? "%d check(s) failed\n" : "ok\n", failures);
  return failures ? EXIT_FAILURE : EXIT_SUCCESS;
}
