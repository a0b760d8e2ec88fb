#include "loopscope/widgets/panels/MethodPanel.hpp"

#include <QComboBox>
#include <QDoubleSpinBox>
#include <QFormLayout>
#include <QHeaderView>
#include <QPushButton>
#include <QSettings>
#include <QSpinBox>
#include <QTreeWidget>
#include <QVBoxLayout>
#include <cmath>

namespace loopscope::widgets {
namespace {
QComboBox* combo(QWidget* parent, const QString& name, const QStringList& items) {
  auto* c = new QComboBox(parent);
  c->setObjectName(name);
  c->addItems(items);
  return c;
}
QStringList toList(const std::vector<std::string>& v) {
  QStringList out;
  for (const auto& s : v) out << QString::fromStdString(s);
  return out;
}
}  // namespace

MethodPanel::MethodPanel(QWidget* parent) : QWidget(parent) {
  auto* layout = new QVBoxLayout(this);
  auto* form = new QFormLayout;
  detector_ = combo(this, "detector", toList(core::detectorNames()));
  descriptor_ = combo(this, "descriptor", toList(core::descriptorNames()));
  coarse_ = combo(this, "coarse", {"TEASER-style", "RANSAC"});  // CoarseMethod order
  fine_ = combo(this, "fine", {"ICP", "GICP", "none"});         // FineMethod order, then none
  profile_ = combo(this, "profile", {"pcl-defaults", "scaled"});
  // "scaled" by default: PCL's own radii find nothing on 0.05 m-voxel submaps (docs/study.md,
  // "Parameters"); until a cloud gives the resolution, a 5 cm voxel.
  profile_->setCurrentText("scaled");
  features_ = core::FeatureSettings::scaled(0.05);
  form->addRow("Detector", detector_);
  form->addRow("Descriptor", descriptor_);
  form->addRow("Coarse", coarse_);
  form->addRow("Fine", fine_);
  form->addRow("Profile", profile_);
  layout->addLayout(form);
  params_ = new QTreeWidget(this);
  params_->setObjectName("parameters");
  params_->setColumnCount(2);
  params_->setHeaderLabels({"Parameter", "Value"});
  params_->header()->setSectionResizeMode(0, QHeaderView::ResizeToContents);
  layout->addWidget(params_, 1);
  auto* reset = new QPushButton("Reset to defaults", this);
  reset->setObjectName("resetParameters");
  layout->addWidget(reset);

  connect(reset, &QPushButton::clicked, this, &MethodPanel::resetToDefaults);
  connect(profile_, &QComboBox::currentTextChanged, this, &MethodPanel::resetToDefaults);
  for (auto* c : {detector_, descriptor_}) {
    connect(c, &QComboBox::currentTextChanged, this, [this] {
      rebuildParameters();
      emit changed();
    });
  }
  for (auto* c : {coarse_, fine_}) {
    connect(c, &QComboBox::currentTextChanged, this, [this] {
      rebuildParameters();
      emit changed();
    });
  }
  rebuildParameters();
}

core::PipelineSettings MethodPanel::alignmentSettings() const {
  core::PipelineSettings s;
  s.coarse.method = coarse_->currentIndex() == 1 ? core::CoarseMethod::Ransac : core::CoarseMethod::Teaser;
  s.runFine = fine_->currentText() != "none";
  s.computeCovariance = true;  // what an accepted verdict stores
  s.fine.method = fine_->currentIndex() == 1 ? core::FineMethod::Gicp : core::FineMethod::RobustPointToPlane;
  if (resolutionM_ > 0.0) core::applyResolutionDefaults(s, resolutionM_);
  alignment_.applyTo(s);
  return s;
}

core::PipelineSettings MethodPanel::settings() const {
  core::PipelineSettings s = alignmentSettings();
  s.detector = detector_->currentText().toStdString();
  s.descriptor = descriptor_->currentText().toStdString();
  s.features = features_;
  return s;
}

void MethodPanel::setResolution(double resolutionM) {
  resolutionM_ = resolutionM;
  if (features_.profile == core::FeatureProfile::Scaled)
    resetToDefaults();
  else
    rebuildParameters();  // the alignment defaults follow the resolution
}
void MethodPanel::setDetector(const QString& name) {
  detector_->setCurrentText(name);
}
void MethodPanel::setDescriptor(const QString& name) {
  descriptor_->setCurrentText(name);
}
void MethodPanel::setProfile(const QString& name) {
  if (profile_->currentText() == name) resetToDefaults();
  profile_->setCurrentText(name);
}

void MethodPanel::resetToDefaults() {
  const bool scaled = profile_->currentText() == "scaled";
  // Before any cloud is loaded "scaled" has no resolution yet: use a 5 cm voxel until then.
  features_ = scaled ? core::FeatureSettings::scaled(resolutionM_ > 0.0 ? resolutionM_ : 0.05)
                     : core::FeatureSettings::pclDefaults();
  alignment_ = {};
  rebuildParameters();
  emit changed();
}

void MethodPanel::rebuildParameters() {
  // The tree deletes its item widgets later; unname them now so lookups see only the new ones.
  for (auto* w : params_->findChildren<QWidget*>(QString(), Qt::FindDirectChildrenOnly)) w->setObjectName(QString());
  for (auto* w : params_->viewport()->findChildren<QWidget*>()) w->setObjectName(QString());
  params_->clear();
  addGroup(detector_->currentText().toStdString());
  addGroup(descriptor_->currentText().toStdString());
  for (const char* g : {"normals", "matching", "general", "coarse", "success", "fine"}) addGroup(g);
  params_->expandAll();
}

void MethodPanel::addGroup(const std::string& group) {
  const bool alignment = group == "coarse" || group == "fine" || group == "success";
  std::vector<core::Parameter> list;
  if (alignment) {
    const core::PipelineSettings a = alignmentSettings();
    if (group == "fine" && !a.runFine) return;
    list = group == "coarse" ? core::describeParameters(a.coarse)
           : group == "fine" ? core::describeParameters(a.fine)
                             : core::describeParameters(a.success);
  } else {
    list = features_.parameters(group);
  }
  auto* top = new QTreeWidgetItem(params_, {QString::fromStdString(group)});
  for (const auto& p : list) {
    auto* item = new QTreeWidgetItem(top, {QString::fromStdString(p.name)});
    item->setToolTip(0, QString::fromStdString(p.description));
    QWidget* editor = nullptr;
    auto apply = [this, group, alignment, name = p.name](double v) {
      const auto st = alignment ? alignment_.set(group, name, v) : features_.setParameter(group, name, v);
      if (!st) lastError_ = QString::fromStdString(st.message());
      emit changed();
    };
    if (p.kind == core::Parameter::Kind::Double) {
      auto* spin = new QDoubleSpinBox(params_);
      spin->setDecimals(6);
      spin->setRange(p.min, p.max);
      spin->setSingleStep(p.value > 0 ? std::pow(10.0, std::floor(std::log10(p.value))) : 0.01);
      spin->setValue(p.value);
      connect(spin, qOverload<double>(&QDoubleSpinBox::valueChanged), this, apply);
      editor = spin;
    } else {
      auto* spin = new QSpinBox(params_);
      spin->setRange(static_cast<int>(std::max(p.min, -1e9)), static_cast<int>(std::min(p.max, 1e9)));
      spin->setValue(static_cast<int>(p.value));
      connect(spin, qOverload<int>(&QSpinBox::valueChanged), this, [apply](int v) { apply(v); });
      editor = spin;
    }
    editor->setObjectName(QString::fromStdString(group + "." + p.name));
    editor->setToolTip(QString::fromStdString(p.description));
    params_->setItemWidget(item, 1, editor);
  }
}

void MethodPanel::saveFor(const QString& key) const {
  QSettings st;
  st.beginGroup("datasets/" + QString(key.toUtf8().toBase64()));
  st.setValue("detector", detector_->currentText());
  st.setValue("descriptor", descriptor_->currentText());
  st.setValue("coarse", coarse_->currentText());
  st.setValue("fine", fine_->currentText());
  st.setValue("features", QString::fromStdString(features_.toJson()));
  st.setValue("alignment", QString::fromStdString(alignment_.toJson()));
  st.endGroup();
}

void MethodPanel::restoreFor(const QString& key) {
  QSettings st;
  st.beginGroup("datasets/" + QString(key.toUtf8().toBase64()));
  if (!st.contains("detector")) return;
  {
    const QSignalBlocker block(profile_);
    const QSignalBlocker self(this);  // no partial saves while restoring
    detector_->setCurrentText(st.value("detector").toString());
    descriptor_->setCurrentText(st.value("descriptor").toString());
    coarse_->setCurrentText(st.value("coarse").toString());
    fine_->setCurrentText(st.value("fine").toString());
    if (auto f = core::FeatureSettings::fromJson(st.value("features").toString().toStdString())) {
      features_ = *f;
      profile_->setCurrentText(QString::fromStdString(core::toString(features_.profile)));
    }
    if (auto a = core::AlignmentOverrides::fromJson(st.value("alignment", "{}").toString().toStdString(), "settings"))
      alignment_ = *a;
    rebuildParameters();
  }
  emit changed();
}

}  // namespace loopscope::widgets
