#include "loopscope/widgets/export/LoopClosureReportWriter.hpp"

#include <vtkActor.h>
#include <vtkImageData.h>
#include <vtkMatrix4x4.h>

#include <QDateTime>
#include <QDir>
#include <QFile>

#include "loopscope/core/alignment/CorrespondenceCsv.hpp"
#include "loopscope/core/base/AtomicFile.hpp"
#include "loopscope/core/cloud/CloudOps.hpp"
#include "loopscope/core/features/FeatureMatching.hpp"
#include "loopscope/core/pipeline/PipelineReport.hpp"
#include "loopscope/core/report/LoopClosureReport.hpp"
#include "loopscope/report/HtmlToPdf.hpp"
#include "loopscope/widgets/scene/OffscreenRenderer.hpp"
#include "loopscope/widgets/scene/SceneBuilder.hpp"

namespace loopscope::widgets {
namespace {

/// Source (orange) over target (blue-grey) seen from above, source placed by T_target_source.
core::Status renderOverlay(const ReportData& d, const Eigen::Isometry3d& T, const QString& path) {
  CloudStyle target;
  target.mode = ColorMode::Uniform;
  target.uniform = {90, 170, 255};
  target.pointSize = 3.f;
  CloudStyle source = target;
  source.uniform = {250, 150, 40};
  auto a = makeCloudActor(d.target, target);
  auto b = makeCloudActor(core::transformCloud(d.source, T), source);
  const auto bounds = core::computeBounds(d.target);
  RenderSpec spec;
  spec.width = 1200;
  spec.height = 900;
  spec.background = {0.1, 0.1, 0.12};
  spec.camera = cameraLookingAt(bounds.min.cast<double>(), bounds.max.cast<double>(), Eigen::Vector3d(0.0, -0.35, 1.0),
                                Eigen::Vector3d(0, 1, 0));
  spec.camera.position = spec.camera.focalPoint + 0.75 * (spec.camera.position - spec.camera.focalPoint);
  return writePngFile(renderOffscreen({a.Get(), b.Get()}, spec), path.toStdString());
}

}  // namespace

bool LoopClosureReportWriter::write(const ReportData& d, const QString& outDir, Written* written, QString* error) {
  QDir dir(outDir);
  if (!dir.mkpath(".")) {
    if (error) *error = outDir + ": cannot create the report folder";
    return false;
  }
  const QString id = QString::fromStdString(d.loopClosure.id);
  Written w;
  // A set half replaced would mix two runs: on a failure (a full disk) none of its files is left.
  auto fail = [&](const QString& why) {
    for (const QString& f : w.all) QFile::remove(f);
    if (error) *error = why + " (nothing of report " + id + " was left in " + outDir + ")";
    return false;
  };
  auto file = [&](const QString& suffix) {
    const QString name = id + suffix;
    w.all << dir.filePath(name);
    return name;
  };
  const auto& r = d.result;
  core::report::LoopClosureReportInput in;
  in.datasetName = d.datasetName;
  in.datasetDir = d.datasetDir.toStdString();
  in.loopClosure = d.loopClosure;
  in.sourcePoints = d.source.size();
  in.targetPoints = d.target.size();
  in.settings = d.settings;
  in.result = r;
  in.generatedAt = QDateTime::currentDateTimeUtc().toString("yyyy-MM-dd hh:mm 'UTC'").toStdString();

  const QString prior = file("-prior.png"), final = file("-final.png");
  const QString csv = file("-correspondences.csv"), json = file("-result.json");
  w.html = dir.filePath(file("-report.html"));
  w.pdf = dir.filePath(file("-report.pdf"));
  for (const auto& [name, pose] :
       {std::pair{prior, d.loopClosure.T_target_source_prior}, std::pair{final, r.T_target_source}}) {
    if (core::Status st = renderOverlay(d, pose, dir.filePath(name)); !st)
      return fail(QString::fromStdString(st.message()));
  }
  in.pictures = {{prior.toStdString(), "Source (orange) over target (blue) at the navigation prior."},
                 {final.toStdString(), "Source over target at the final estimate (" +
                                           std::string(r.fine && r.fine->valid ? "fine"
                                                       : r.coarse.valid        ? "coarse"
                                                                               : "prior") +
                                           ")."}};

  for (const auto& [name, text] : {std::pair{csv, core::noiseBoundCsvComment(d.settings.coarse.noiseBoundM) +
                                                      core::correspondencesToCsv(r.features, d.source, d.target)},
                                   std::pair{json, core::pipelineResultToJson(r, d.settings, d.loopClosure.id)}}) {
    if (core::Status st = core::writeFileAtomically(dir.filePath(name).toStdString(), text); !st) {
      return fail(QString::fromStdString(st.message()));
    }
    in.exports.push_back(name.toStdString());
  }
  const QString html = QString::fromStdString(core::report::loopClosureReportHtml(in));
  if (core::Status st = core::writeFileAtomically(w.html.toStdString(), html.toStdString()); !st) {
    return fail(QString::fromStdString(st.message()));
  }
  report::PdfSettings o;
  o.title = ("loopscope report " + id).toStdString();
  o.imageDir = dir.path().toStdString();
  o.layoutDpi = 150;
  if (core::Status st = report::htmlToPdf(html.toStdString(), w.pdf.toStdString(), o); !st) {
    return fail(QString::fromStdString(st.message()));
  }
  if (written) *written = w;
  return true;
}

}  // namespace loopscope::widgets
