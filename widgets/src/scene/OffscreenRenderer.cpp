#include "loopscope/widgets/scene/OffscreenRenderer.hpp"

#include <vtkCamera.h>
#include <vtkImageData.h>
#include <vtkImageDifference.h>
#include <vtkPNGReader.h>
#include <vtkPNGWriter.h>
#include <vtkProp.h>
#include <vtkRenderWindow.h>
#include <vtkRenderer.h>
#include <vtkUnsignedCharArray.h>
#include <vtkWindowToImageFilter.h>

#include <algorithm>
#include <cmath>
#include <filesystem>

#include "loopscope/core/base/AtomicFile.hpp"

namespace loopscope::widgets {

CameraSpec cameraLookingAt(const Eigen::Vector3d& min, const Eigen::Vector3d& max, const Eigen::Vector3d& fromDir,
                           const Eigen::Vector3d& viewUp) {
  CameraSpec cam;
  const Eigen::Vector3d center = 0.5 * (min + max);
  const double radius = std::max(0.5 * (max - min).norm(), 1e-6);
  cam.focalPoint = center;
  cam.viewAngleDeg = 30.0;
  const double distance = radius / std::sin(cam.viewAngleDeg * M_PI / 360.0);
  cam.position = center + fromDir.normalized() * distance;
  cam.viewUp = viewUp;
  cam.parallelScale = radius;
  return cam;
}

vtkSmartPointer<vtkImageData> renderOffscreen(const std::vector<vtkProp*>& props, const RenderSpec& spec) {
  auto renderer = vtkSmartPointer<vtkRenderer>::New();
  renderer->SetBackground(spec.background[0], spec.background[1], spec.background[2]);
  for (auto* prop : props) renderer->AddViewProp(prop);
  vtkCamera* cam = renderer->GetActiveCamera();
  cam->SetPosition(spec.camera.position.data());
  cam->SetFocalPoint(spec.camera.focalPoint.data());
  cam->SetViewUp(spec.camera.viewUp.data());
  cam->SetViewAngle(spec.camera.viewAngleDeg);
  cam->SetParallelProjection(spec.camera.parallel);
  cam->SetParallelScale(spec.camera.parallelScale);
  renderer->ResetCameraClippingRange();

  auto window = vtkSmartPointer<vtkRenderWindow>::New();
  window->SetOffScreenRendering(1);
  window->SetMultiSamples(0);  // multisampling differs between drivers; baselines must not
  window->SetSize(spec.width, spec.height);
  window->AddRenderer(renderer);
  window->Render();

  auto grab = vtkSmartPointer<vtkWindowToImageFilter>::New();
  grab->SetInput(window);
  grab->SetInputBufferTypeToRGB();
  grab->ReadFrontBufferOff();
  grab->Update();
  auto image = vtkSmartPointer<vtkImageData>::New();
  image->DeepCopy(grab->GetOutput());
  for (auto* prop : props) renderer->RemoveViewProp(prop);
  window->Finalize();
  return image;
}

core::Status writePngFile(vtkImageData* image, const std::string& path) {
  std::error_code ec;
  const auto parent = std::filesystem::path(path).parent_path();
  if (!parent.empty()) std::filesystem::create_directories(parent, ec);
  // Encoded in memory, written temp + rename: a full disk leaves no truncated picture.
  auto writer = vtkSmartPointer<vtkPNGWriter>::New();
  writer->WriteToMemoryOn();
  writer->SetInputData(image);
  writer->Write();
  vtkUnsignedCharArray* png = writer->GetResult();
  if (!image || writer->GetErrorCode() != 0 || !png || png->GetNumberOfValues() == 0)
    return core::makeError(core::ErrorCode::IoError, path + ": the picture could not be encoded as PNG");
  const auto* bytes = reinterpret_cast<const char*>(png->GetPointer(0));
  return core::writeFileAtomically(path, std::string(bytes, bytes + png->GetNumberOfValues()));
}

bool writePng(vtkImageData* image, const std::string& path) {
  return writePngFile(image, path).isOk();
}

vtkSmartPointer<vtkImageData> readPng(const std::string& path) {
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) return nullptr;
  auto reader = vtkSmartPointer<vtkPNGReader>::New();
  if (!reader->CanReadFile(path.c_str())) return nullptr;
  reader->SetFileName(path.c_str());
  reader->Update();
  auto image = vtkSmartPointer<vtkImageData>::New();
  image->DeepCopy(reader->GetOutput());
  return image;
}

ImageComparison compareImages(vtkImageData* actual, vtkImageData* baseline) {
  ImageComparison out;
  if (!actual || !baseline) return out;
  int da[3], db[3];
  actual->GetDimensions(da);
  baseline->GetDimensions(db);
  out.sameSize = da[0] == db[0] && da[1] == db[1];
  if (!out.sameSize) return out;
  auto diff = vtkSmartPointer<vtkImageDifference>::New();
  diff->SetInputData(actual);
  diff->SetImageData(baseline);
  diff->SetThreshold(0);
  diff->SetAllowShift(false);
  diff->SetAveraging(false);
  diff->Update();
  out.thresholdedError = diff->GetThresholdedError();

  const int ca = actual->GetNumberOfScalarComponents();
  const int cb = baseline->GetNumberOfScalarComponents();
  const int channels = std::min({ca, cb, 3});
  std::size_t differing = 0;
  const std::size_t pixels = static_cast<std::size_t>(da[0]) * da[1];
  auto* pa = static_cast<unsigned char*>(actual->GetScalarPointer());
  auto* pb = static_cast<unsigned char*>(baseline->GetScalarPointer());
  for (std::size_t i = 0; i < pixels; ++i) {
    double worst = 0.0;
    for (int k = 0; k < channels; ++k) {
      worst = std::max(worst, std::abs(double(pa[i * ca + k]) - double(pb[i * cb + k])));
    }
    out.maxPixelDiff = std::max(out.maxPixelDiff, worst);
    differing += worst > 32.0 ? 1 : 0;
  }
  out.fractionDifferent = pixels ? double(differing) / double(pixels) : 0.0;
  return out;
}

}  // namespace loopscope::widgets
