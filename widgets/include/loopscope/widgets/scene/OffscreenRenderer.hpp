#pragma once
// Renders actors offscreen with a fixed camera (Mesa llvmpipe under Xvfb; Debian's VTK has no
// OSMesa), for tests, screenshots and reports.
#include <vtkSmartPointer.h>

#include <Eigen/Core>
#include <string>
#include <vector>

#include "loopscope/core/base/Status.hpp"

class vtkProp;
class vtkImageData;

namespace loopscope::widgets {

struct CameraSpec {
  Eigen::Vector3d position{0.0, 0.0, 1.0};
  Eigen::Vector3d focalPoint{0.0, 0.0, 0.0};
  Eigen::Vector3d viewUp{0.0, 1.0, 0.0};
  double viewAngleDeg = 30.0;
  bool parallel = false;
  double parallelScale = 1.0;  ///< half-height of the view in world units, when parallel
};

/// A camera looking at the bounds of `min`..`max` from direction `fromDir` (world).
CameraSpec cameraLookingAt(const Eigen::Vector3d& min, const Eigen::Vector3d& max, const Eigen::Vector3d& fromDir,
                           const Eigen::Vector3d& viewUp);

struct RenderSpec {
  int width = 300;
  int height = 300;
  std::array<double, 3> background = {0.1, 0.1, 0.12};
  CameraSpec camera;
};

/// Renders and returns an RGB image (origin bottom-left, as VTK stores it).
vtkSmartPointer<vtkImageData> renderOffscreen(const std::vector<vtkProp*>& props, const RenderSpec& spec);

/// Writes a PNG (encoded in memory, then temp + rename); the error names the path and the reason.
core::Status writePngFile(vtkImageData* image, const std::string& path);
/// writePngFile, as a yes / no.
bool writePng(vtkImageData* image, const std::string& path);
vtkSmartPointer<vtkImageData> readPng(const std::string& path);

struct ImageComparison {
  bool sameSize = false;
  double thresholdedError = 0.0;   ///< vtkImageDifference's thresholded error
  double maxPixelDiff = 0.0;       ///< largest per-channel difference, 0..255
  double fractionDifferent = 0.0;  ///< fraction of pixels with any channel differing by > 32
};

ImageComparison compareImages(vtkImageData* actual, vtkImageData* baseline);

}  // namespace loopscope::widgets
