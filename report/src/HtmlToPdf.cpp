#include "loopscope/report/HtmlToPdf.hpp"

#include <QAbstractTextDocumentLayout>
#include <QBuffer>
#include <QDir>
#include <QFile>
#include <QFileInfo>
#include <QImage>
#include <QPageLayout>
#include <QPageSize>
#include <QPainter>
#include <QPdfWriter>
#include <QRegularExpression>
#include <QTextBlock>
#include <QTextCursor>
#include <QTextDocument>
#include <QUrl>
#include <cmath>

#include "loopscope/core/base/AtomicFile.hpp"
#include "loopscope/report/HeadlessGui.hpp"

namespace loopscope::report {

namespace {

/// The first heading that would sit in the last fifth of a page (or be split across two), by
/// its order among the document's headings; -1 when none.
int firstStrandedHeading(QTextDocument& doc) {
  const double page = doc.pageSize().height();
  if (!(page > 0.0)) return -1;
  doc.documentLayout()->documentSize();  // the whole layout, not the lazily done part
  int ordinal = -1;
  for (QTextBlock b = doc.begin(); b.isValid(); b = b.next()) {
    const QTextBlockFormat f = b.blockFormat();
    if (f.headingLevel() == 0) continue;
    ++ordinal;
    if (f.pageBreakPolicy() & QTextFormat::PageBreak_AlwaysBefore) continue;
    const QRectF r = doc.documentLayout()->blockBoundingRect(b);
    const double pageEnd = (std::floor(r.top() / page) + 1.0) * page;
    if (r.bottom() > pageEnd - 0.2 * page) return ordinal;
  }
  return -1;
}

/// Lays `html` out on `doc`'s pages so that no heading is cut in two or left alone at a page's
/// foot, away from its table or figure: such a heading starts the next page instead. The HTML
/// is edited and laid out afresh each time (a document changed in place is laid out lazily).
void setHtmlKeepingHeadings(QTextDocument& doc, QString html) {
  static const QRegularExpression heading(R"re(<h([1-6])(?=[\s>]))re");
  for (int pass = 0; pass < 64; ++pass) {
    doc.setHtml(html);
    const int k = firstStrandedHeading(doc);
    if (k < 0) return;
    auto it = heading.globalMatch(html);
    for (int i = 0; it.hasNext(); ++i) {
      const auto m = it.next();
      if (i != k) continue;
      html.insert(m.capturedEnd(), " style=\"page-break-before: always\"");
      break;
    }
  }
}

}  // namespace

core::Status htmlToPdf(const std::string& html, const std::string& pdfPath, const PdfSettings& settings) {
  if (core::Status st = ensureHeadlessGui(); !st) return st;
  QString text = QString::fromStdString(html);
  QTextDocument doc;
  // QTextDocument does not decode data URIs: each embedded PNG becomes a named resource.
  static const QRegularExpression dataUri(R"re(src="data:image/png;base64,([A-Za-z0-9+/=]+)")re");
  QString out;
  int last = 0, n = 0;
  auto it = dataUri.globalMatch(text);
  while (it.hasNext()) {
    const auto m = it.next();
    QImage image;
    image.loadFromData(QByteArray::fromBase64(m.captured(1).toLatin1()), "PNG");
    const QString name = QString("loopscope-image-%1.png").arg(n++);
    doc.addResource(QTextDocument::ImageResource, QUrl(name), image);
    out += text.mid(last, m.capturedStart() - last) + "src=\"" + name + "\"";
    last = m.capturedEnd();
  }
  out += text.mid(last);
  // Pictures named relative to imageDir (a per-loop-closure report's PNGs beside it).
  const QDir images(QString::fromStdString(settings.imageDir.empty()
                                               ? QFileInfo(QString::fromStdString(pdfPath)).absolutePath().toStdString()
                                               : settings.imageDir));
  static const QRegularExpression fileSrc(R"re(<img[^>]*src="([^"]+)")re");
  for (auto files = fileSrc.globalMatch(out); files.hasNext();) {
    const QString name = files.next().captured(1);
    if (name.startsWith("loopscope-image-")) continue;  // decoded above
    const QImage image(images.filePath(name));
    if (image.isNull()) {
      return core::makeError(core::ErrorCode::IoError, images.filePath(name).toStdString() + ": picture for " +
                                                           pdfPath +
                                                           " cannot be read; write it first or drop it from the HTML");
    }
    doc.addResource(QTextDocument::ImageResource, QUrl(name), image);
  }
  // Images wider than the page are scaled down (QTextDocument would clip them).
  static const QRegularExpression width(R"re(<img width="(\d+)")re");
  QString fitted;
  last = 0;
  it = width.globalMatch(out);
  while (it.hasNext()) {
    const auto m = it.next();
    const int w = std::min(m.captured(1).toInt(), settings.maxImageWidthPx);
    fitted += out.mid(last, m.capturedStart() - last) + QString("<img width=\"%1\"").arg(w);
    last = m.capturedEnd();
  }
  fitted += out.mid(last);
  doc.setDefaultFont(QFont("DejaVu Sans", 9));

  // Drawn into memory and written with checked writes, temp + rename: a full disk or a kill
  // leaves the previous PDF (or none), never a truncated one (QPdfWriter does not report write errors).
  QByteArray bytes;
  {
    QBuffer buffer(&bytes);
    buffer.open(QIODevice::WriteOnly);
    QPdfWriter writer(&buffer);
    writer.setTitle(QString::fromStdString(settings.title));
    writer.setCreator("loopscope");
    writer.setPageSize(QPageSize(QPageSize::A4));
    writer.setPageMargins(QMarginsF(settings.marginMm, settings.marginMm, settings.marginMm, settings.marginMm),
                          QPageLayout::Millimeter);
    // Laid out on the PDF's own pages (96 dpi unless asked: a picture's pixels are its size on
    // the screen), so we know where each page ends and can keep headings off a page's foot.
    writer.setResolution(settings.layoutDpi > 0 ? settings.layoutDpi : 96);
    doc.documentLayout()->setPaintDevice(&writer);
    const QSizeF page = writer.pageLayout().paintRectPixels(writer.resolution()).size();
    doc.setPageSize(page);
    setHtmlKeepingHeadings(doc, fitted);
    QPainter painter(&writer);
    if (!painter.isActive()) return core::makeError(core::ErrorCode::IoError, "could not write " + pdfPath);
    const int pages = doc.pageCount();
    QFont small = doc.defaultFont();
    small.setPointSizeF(small.pointSizeF() * 0.85);
    for (int i = 0; i < pages; ++i) {
      if (i > 0) writer.newPage();
      painter.save();
      painter.translate(0, -i * page.height());
      doc.drawContents(&painter, QRectF(0, i * page.height(), page.width(), page.height()));
      painter.restore();
      // The page number in the bottom margin, "n of N".
      painter.setFont(small);
      painter.setPen(QColor(110, 110, 110));
      painter.drawText(QRectF(0, page.height(), page.width(), writer.resolution() * 0.4),
                       Qt::AlignRight | Qt::AlignVCenter, QString("%1 of %2").arg(i + 1).arg(pages));
    }
  }
  if (bytes.isEmpty()) return core::makeError(core::ErrorCode::IoError, "could not draw " + pdfPath);
  return core::writeFileAtomically(pdfPath, bytes.toStdString());
}

}  // namespace loopscope::report
