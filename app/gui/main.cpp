// loopscope: the desktop inspection tool.
#include <QVTKOpenGLNativeWidget.h>
#include <vtkActor.h>
#include <vtkImageData.h>

#include <QApplication>
#include <QCommandLineParser>
#include <QSurfaceFormat>
#include <iostream>

#include "ScriptedRun.hpp"
#include "loopscope/core/base/Version.hpp"
#include "loopscope/core/io/CloudIO.hpp"
#include "loopscope/widgets/scene/OffscreenRenderer.hpp"
#include "loopscope/widgets/scene/SceneBuilder.hpp"
#include "loopscope/widgets/window/MainWindow.hpp"

namespace {
/// `--screenshot FILE`: render the clouds offscreen at the given size and exit.
int screenshot(const QStringList& files, const QString& out, const QString& colorBy, const QString& size) {
  using namespace loopscope;
  widgets::CloudStyle style;
  style.mode = colorBy == "rgb"       ? widgets::ColorMode::Rgb
               : colorBy == "uniform" ? widgets::ColorMode::Uniform
                                      : widgets::ColorMode::Elevation;
  style.uniform = {230, 60, 200};  // uncoloured points stand out in rgb mode
  style.pointSize = 3.f;
  std::vector<vtkSmartPointer<vtkActor>> actors;
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(1e300), hi = Eigen::Vector3d::Constant(-1e300);
  for (const auto& f : files) {
    auto cloud = core::loadCloud(f.toStdString());
    if (!cloud) {
      std::cerr << "loopscope: error: " << cloud.status().message() << "\n";
      return 1;
    }
    const auto b = core::computeBounds(*cloud);
    lo = lo.cwiseMin(b.min.cast<double>());
    hi = hi.cwiseMax(b.max.cast<double>());
    actors.push_back(widgets::makeCloudActor(*cloud, style));
  }
  widgets::RenderSpec spec;
  const QStringList wh = size.split('x');
  spec.width = wh.value(0).toInt() > 0 ? wh.value(0).toInt() : 1200;
  spec.height = wh.value(1).toInt() > 0 ? wh.value(1).toInt() : 900;
  spec.camera = widgets::cameraLookingAt(lo, hi, Eigen::Vector3d(0.35, -0.6, 1.0), Eigen::Vector3d(0, 0, 1));
  // The bounding sphere leaves a flat submap small in the frame: come a little closer.
  spec.camera.position = spec.camera.focalPoint + 0.7 * (spec.camera.position - spec.camera.focalPoint);
  std::vector<vtkProp*> props;
  for (auto& a : actors) props.push_back(a.Get());
  if (!widgets::writePng(widgets::renderOffscreen(props, spec), out.toStdString())) {
    std::cerr << "loopscope: error: " << out.toStdString() << ": cannot write the screenshot\n";
    return 1;
  }
  std::cout << "wrote " << out.toStdString() << "\n";
  return 0;
}
}  // namespace

int main(int argc, char** argv) {
  try {
    // Must run before the QApplication exists, or the VTK widget gets a wrong GL context.
    QSurfaceFormat::setDefaultFormat(QVTKOpenGLNativeWidget::defaultFormat());
    QApplication::setAttribute(Qt::AA_EnableHighDpiScaling);
    QApplication::setAttribute(Qt::AA_UseHighDpiPixmaps);
    QApplication app(argc, argv);
    QApplication::setOrganizationName("loopscope");
    QApplication::setApplicationName("loopscope");
    QApplication::setApplicationVersion(QString::fromStdString(loopscope::core::version()));

    QCommandLineParser parser;
    parser.setApplicationDescription("Loop-closure inspection for subsea point-cloud submaps");
    parser.addHelpOption();
    parser.addVersionOption();
    parser.addPositionalArgument("clouds", "A dataset folder, or one or two cloud files (source, target)");
    parser.addOption({"screenshot", "Render the clouds offscreen to FILE (PNG) and exit", "FILE"});
    parser.addOption({"color-by", "elevation (default), rgb or uniform, for --screenshot", "MODE", "elevation"});
    parser.addOption({"size", "Screenshot size WIDTHxHEIGHT", "SIZE", "1200x900"});
    parser.addOption({"lc", "Loop closure to open from the dataset", "ID"});
    parser.addOption({"detector", "Keypoint detector to pick", "NAME"});
    parser.addOption({"descriptor", "Descriptor to pick", "NAME"});
    parser.addOption({"profile", "Feature profile: scaled (default) or pcl-defaults", "PROFILE"});
    parser.addOption({"show-consistency", "Show the per-cell self-consistency error map after a run"});
    parser.addOption({"run", "Run all stages once the clouds are loaded; print the results when done"});
    parser.addOption({"stage",
                      "Run the stages up to STAGE (detect, describe, match, coarse, fine), then print the results",
                      "STAGE"});
    parser.addOption({"quit", "With --run / --stage: quit once the results are printed"});
    parser.addOption({"grab", "Same as --window-screenshot; the window is first resized to --size", "FILE"});
    parser.addOption({"layout", "side-by-side, overlaid, vertical (default) or split", "LAYOUT"});
    parser.addOption(
        {"lines", "Lines to draw: none, all, inliers-outliers (default), inliers, outliers, clique", "LINES"});
    parser.addOption({"camera", "Camera preset after the run: top, along-track or iso", "PRESET"});
    parser.addOption({"error-map", "Self-consistency map to show after the run: prior, coarse or fine", "POSE"});
    parser.addOption({"view-screenshot",
                      "Once loaded (and run, with --run / --stage): save the 3D view at --size to FILE (PNG) and quit",
                      "FILE"});
    parser.addOption({"window-screenshot",
                      "Once loaded (and run, with --run / --stage): save the whole window to FILE (PNG) and quit",
                      "FILE"});
    parser.addOption({"show-agreement", "Show the categorisation agreement table"});
    parser.addOption(
        {"show-trajectory", "Show the Trajectory tab: navigation, optimised and true tracks, closures by verdict"});
    parser.addOption(
        {"report", "Once the loop closure (--lc) is loaded: write its report (PDF, HTML, CSV, JSON) into DIR and quit",
         "DIR"});
    parser.process(app);
    const QStringList files = parser.positionalArguments();
    if (parser.isSet("screenshot")) {
      return screenshot(files, parser.value("screenshot"), parser.value("color-by"), parser.value("size"));
    }

    loopscope::widgets::MainWindow window;
    const int bad = loopscope::gui::scriptWindow(window, parser);
    if (bad != 0) return bad;
    return app.exec();
  } catch (const std::exception& e) {
    std::cerr << "loopscope: error: " << e.what() << "\n";
    return 1;
  }
}
