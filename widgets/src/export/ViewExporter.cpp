#include "loopscope/widgets/export/ViewExporter.hpp"

#include <vtkActor.h>
#include <vtkCamera.h>
#include <vtkImageData.h>
#include <vtkPolyDataMapper.h>
#include <vtkPropCollection.h>
#include <vtkProperty.h>
#include <vtkRenderer.h>

#include <QBuffer>
#include <QClipboard>
#include <QFileInfo>
#include <QGuiApplication>
#include <QPainter>
#include <cmath>
#include <vector>

#include "loopscope/core/base/AtomicFile.hpp"
#include "loopscope/widgets/scene/OffscreenRenderer.hpp"
#include "loopscope/widgets/views/CloudView.hpp"
#include "loopscope/widgets/views/InspectionView.hpp"

namespace loopscope::widgets {
namespace {

QImage toQImage(vtkImageData* image) {
  int dims[3];
  image->GetDimensions(dims);
  const int channels = image->GetNumberOfScalarComponents();
  QImage out(dims[0], dims[1], QImage::Format_RGB888);
  const auto* src = static_cast<const unsigned char*>(image->GetScalarPointer());
  for (int y = 0; y < dims[1]; ++y) {
    uchar* row = out.scanLine(dims[1] - 1 - y);  // VTK's origin is bottom-left
    for (int x = 0; x < dims[0]; ++x) {
      const unsigned char* p = src + (std::size_t(y) * dims[0] + x) * channels;
      row[3 * x] = p[0];
      row[3 * x + 1] = p[1];
      row[3 * x + 2] = p[2];
    }
  }
  return out;
}

/// Metres per pixel at the focal point, for the scale bar.
double metresPerPixel(vtkCamera* cam, int heightPx) {
  const double visible = cam->GetParallelProjection()
                             ? 2.0 * cam->GetParallelScale()
                             : 2.0 * cam->GetDistance() * std::tan(cam->GetViewAngle() * M_PI / 360.0);
  return visible / std::max(heightPx, 1);
}

void drawScaleBar(QImage& image, double mPerPx) {
  const double lengthM = niceScaleLengthM(mPerPx, image.width() * 0.18);
  if (!(lengthM > 0)) return;
  const int px = static_cast<int>(std::lround(lengthM / mPerPx));
  QPainter p(&image);
  p.setRenderHint(QPainter::Antialiasing);
  const int unit = std::max(image.height() / 60, 8);
  const int x0 = 2 * unit, y0 = image.height() - 2 * unit;
  p.setPen(QPen(Qt::white, std::max(unit / 4, 2)));
  p.drawLine(x0, y0, x0 + px, y0);
  p.drawLine(x0, y0 - unit / 2, x0, y0 + unit / 2);
  p.drawLine(x0 + px, y0 - unit / 2, x0 + px, y0 + unit / 2);
  QFont f = p.font();
  f.setPixelSize(unit * 3 / 2);
  p.setFont(f);
  const QString label = lengthM >= 1.0 ? QString("%1 m").arg(lengthM) : QString("%1 cm").arg(lengthM * 100.0);
  p.drawText(QRect(x0, y0 - 3 * unit, px, 2 * unit), Qt::AlignHCenter | Qt::AlignBottom, label);
}

void drawLegend(QImage& image, const QStringList& lines) {
  if (lines.isEmpty()) return;
  QPainter p(&image);
  QFont f = p.font();
  const int px = std::max(image.height() / 45, 10);
  f.setPixelSize(px);
  QFont bold = f;
  bold.setBold(true);
  int w = 0;
  for (int i = 0; i < lines.size(); ++i) w = std::max(w, QFontMetrics(i ? f : bold).horizontalAdvance(lines[i]));
  const int pad = px / 2, lineH = px * 14 / 10;
  const QRect box(px, px, w + 2 * pad, lines.size() * lineH + 2 * pad);
  p.fillRect(box, QColor(0, 0, 0, 150));
  p.setPen(Qt::white);
  for (int i = 0; i < lines.size(); ++i) {
    p.setFont(i ? f : bold);
    p.drawText(QRect(box.left() + pad, box.top() + pad + i * lineH, w, lineH), Qt::AlignVCenter | Qt::AlignLeft,
               lines[i]);
  }
}

}  // namespace

double niceScaleLengthM(double metresPerPixel, double targetPixels) {
  if (!(metresPerPixel > 0) || !(targetPixels > 0)) return 0.0;
  const double raw = metresPerPixel * targetPixels;
  const double decade = std::pow(10.0, std::floor(std::log10(raw)));
  double best = decade;
  for (double m : {1.0, 2.0, 5.0, 10.0}) {
    if (std::abs(m * decade - raw) < std::abs(best - raw)) best = m * decade;
  }
  return best;
}

QImage ViewExporter::renderView(CloudView* view, int width, int height, bool scaleBar) {
  vtkRenderer* ren = view->renderer();
  const double pixelScale = std::max(1.0, double(height) / std::max(view->height(), 1));
  // Own actors and mappers over the same data: OpenGL buffers are per mapper and context.
  std::vector<vtkSmartPointer<vtkActor>> copies;
  vtkPropCollection* props = ren->GetViewProps();
  props->InitTraversal();
  while (vtkProp* prop = props->GetNextProp()) {
    auto* actor = vtkActor::SafeDownCast(prop);
    if (!actor || !actor->GetVisibility()) continue;
    auto copy = vtkSmartPointer<vtkActor>::New();
    copy->ShallowCopy(actor);
    // Point sizes and line widths are in pixels: scale them with the image, so a large
    // screenshot looks like the view, not like a sparser cloud.
    auto property = vtkSmartPointer<vtkProperty>::New();
    property->DeepCopy(actor->GetProperty());
    property->SetPointSize(float(actor->GetProperty()->GetPointSize() * pixelScale));
    property->SetLineWidth(float(actor->GetProperty()->GetLineWidth() * pixelScale));
    copy->SetProperty(property);
    if (auto* mapper = vtkPolyDataMapper::SafeDownCast(actor->GetMapper())) {
      auto m = vtkSmartPointer<vtkPolyDataMapper>::New();
      // vtkMapper's copy (colours, lookup table, scalar mode), not the OpenGL mapper's, which
      // also copies deprecated shader-code fields and warns.
      m->vtkMapper::ShallowCopy(mapper);
      m->SetInputData(mapper->GetInput());
      copy->SetMapper(m);
    }
    copies.push_back(copy);
  }
  RenderSpec spec;
  spec.width = width;
  spec.height = height;
  ren->GetBackground(spec.background.data());
  vtkCamera* cam = ren->GetActiveCamera();
  double v[3];
  cam->GetPosition(v);
  spec.camera.position = Eigen::Vector3d(v[0], v[1], v[2]);
  cam->GetFocalPoint(v);
  spec.camera.focalPoint = Eigen::Vector3d(v[0], v[1], v[2]);
  cam->GetViewUp(v);
  spec.camera.viewUp = Eigen::Vector3d(v[0], v[1], v[2]);
  spec.camera.viewAngleDeg = cam->GetViewAngle();
  spec.camera.parallel = cam->GetParallelProjection();
  spec.camera.parallelScale = cam->GetParallelScale();
  std::vector<vtkProp*> raw;
  for (auto& c : copies) raw.push_back(c.Get());
  QImage image = toQImage(renderOffscreen(raw, spec));
  if (scaleBar) drawScaleBar(image, metresPerPixel(cam, height));
  return image;
}

QImage ViewExporter::render(InspectionView* view, const ScreenshotOptions& o) {
  QImage image;
  if (o.allViews && view->isSplit()) {
    const int half = o.width / 2;
    const QImage a = renderView(view->sourceView(), half, o.height, o.scaleBar);
    const QImage b = renderView(view->cloudView(), o.width - half, o.height, o.scaleBar);
    image = QImage(o.width, o.height, QImage::Format_RGB888);
    QPainter p(&image);
    p.drawImage(0, 0, a);
    p.drawImage(half, 0, b);
    p.setPen(QPen(Qt::white, 2));
    p.drawLine(half, 0, half, o.height);
  } else {
    image = renderView(view->cloudView(), o.width, o.height, o.scaleBar);
  }
  if (o.legend) drawLegend(image, o.legendLines);
  return image;
}

bool ViewExporter::save(InspectionView* view, const QString& path, const ScreenshotOptions& options, QString* error) {
  const QImage image = render(view, options);
  if (image.isNull()) {
    if (error) *error = path + ": nothing was rendered (is a loop closure open?)";
    return false;
  }
  return savePngAtomically(image, path, error);
}

bool savePngAtomically(const QImage& image, const QString& path, QString* error) {
  QByteArray bytes;
  QBuffer buffer(&bytes);
  buffer.open(QIODevice::WriteOnly);
  if (!image.save(&buffer, "PNG")) {
    if (error) *error = path + ": the image could not be encoded as PNG";
    return false;
  }
  const core::Status st = core::writeFileAtomically(path.toStdString(), bytes.toStdString());
  if (!st) {
    if (error)
      *error = QString::fromStdString(st.message()) + " (does the folder " + QFileInfo(path).absolutePath() +
               " exist and is it writable?)";
    return false;
  }
  return true;
}

QImage ViewExporter::copyToClipboard(InspectionView* view, const ScreenshotOptions& options) {
  const QImage image = render(view, options);
  QGuiApplication::clipboard()->setImage(image);
  return image;
}

}  // namespace loopscope::widgets
