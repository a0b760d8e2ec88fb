#pragma once
// Screenshots of the 3D inspection view at any resolution (offscreen, so larger than the
// screen), with an optional legend and metric scale bar drawn on top, to PNG or the clipboard.
// The view's actors are copied with their own mappers for the offscreen window, so the
// on-screen widget's OpenGL resources are never shared with another context.
#include <QImage>
#include <QString>
#include <QStringList>

namespace loopscope::widgets {

class CloudView;
class InspectionView;

struct ScreenshotOptions {
  int width = 2400;       ///< pixels
  int height = 1600;      ///< pixels
  bool allViews = false;  ///< split layout: both views side by side (else the main view)
  bool legend = true;
  bool scaleBar = true;
  QStringList legendLines;  ///< first line is the title
};

/// A "nice" scale-bar length (1, 2 or 5 x 10^k metres) close to `targetPixels` on screen.
double niceScaleLengthM(double metresPerPixel, double targetPixels);

/// Writes `image` as a PNG atomically (encoded in memory, then a temporary file renamed over
/// `path`): a kill or a full disk leaves the old file or none, never half a PNG.
bool savePngAtomically(const QImage& image, const QString& path, QString* error);

class ViewExporter {
 public:
  /// Renders one view's scene offscreen at width x height with its current camera.
  static QImage renderView(CloudView* view, int width, int height, bool scaleBar);
  /// The inspection view as options say (one or both views, legend, scale bar).
  static QImage render(InspectionView* view, const ScreenshotOptions& options);
  /// Renders and writes a PNG; false with `error` naming the file on failure.
  static bool save(InspectionView* view, const QString& path, const ScreenshotOptions& options, QString* error);
  /// Renders and puts the image on the clipboard.
  static QImage copyToClipboard(InspectionView* view, const ScreenshotOptions& options);
};

}  // namespace loopscope::widgets
