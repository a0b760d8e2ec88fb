#include "loopscope/widgets/scene/FeatureScene.hpp"

#include <vtkActor.h>
#include <vtkCellArray.h>
#include <vtkCellData.h>
#include <vtkDoubleArray.h>
#include <vtkLookupTable.h>
#include <vtkMatrix4x4.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkPolyDataMapper.h>
#include <vtkProperty.h>
#include <vtkScalarBarActor.h>
#include <vtkTextProperty.h>

#include <algorithm>

#include "loopscope/widgets/scene/SceneBuilder.hpp"

namespace loopscope::widgets {
namespace {
vtkSmartPointer<vtkActor> actorFor(vtkPolyData* poly, std::array<unsigned char, 3> color) {
  auto mapper = vtkSmartPointer<vtkPolyDataMapper>::New();
  mapper->SetInputData(poly);
  mapper->ScalarVisibilityOff();
  auto actor = vtkSmartPointer<vtkActor>::New();
  actor->SetMapper(mapper);
  actor->GetProperty()->SetColor(color[0] / 255.0, color[1] / 255.0, color[2] / 255.0);
  actor->GetProperty()->LightingOff();
  return actor;
}
Eigen::Vector3d mapped(const Eigen::Isometry3d& T, const Eigen::Vector3f& p) {
  return T * p.cast<double>();
}
}  // namespace

LayoutTransforms layoutTransforms(Layout layout, const core::Bounds& source, const core::Bounds& target,
                                  const Eigen::Isometry3d& T_target_source,
                                  const std::optional<Eigen::Isometry3d>& T_shift) {
  LayoutTransforms t;
  const double depth = std::max({source.extent().x(), source.extent().y(), target.extent().x(), target.extent().y()});
  switch (layout) {
    case Layout::SideBySide: {
      // Source mapped by the estimate (so it moves with every ICP iterate), then shifted along +x
      // so that the sphere around its box, mapped by T_shift, clears the target's box by a tenth
      // of a width. A sphere, not the box: an estimate rotated away from T_shift (a wrong coarse
      // result, a bunny turned 45 deg) would swing a box's corner back over the target.
      const Eigen::Isometry3d& T = T_shift ? *T_shift : T_target_source;
      const Eigen::Vector3d centre = 0.5 * (source.min + source.max).cast<double>();
      const double radius = 0.5 * (source.max - source.min).cast<double>().norm();
      const double left = (T * centre).x() - radius;
      t.T_display_source = Eigen::Translation3d(target.max.x() - left + 0.1 * depth, 0.0, 0.0) * T_target_source;
      break;
    }
    case Layout::Overlaid:
      t.T_display_source = T_target_source;
      break;
    case Layout::VerticallySeparated:
      t.T_display_source = Eigen::Translation3d(0.0, 0.0, 0.6 * depth) * T_target_source;
      break;
  }
  return t;
}

vtkSmartPointer<vtkActor> makeKeypointActor(const core::Cloud& cloud, const std::vector<int>& indices,
                                            const Eigen::Isometry3d& T, std::array<unsigned char, 3> color,
                                            float pointSize) {
  auto points = vtkSmartPointer<vtkPoints>::New();
  auto verts = vtkSmartPointer<vtkCellArray>::New();
  for (int i : indices) {
    if (i < 0 || static_cast<std::size_t>(i) >= cloud.size()) continue;
    const Eigen::Vector3d p = mapped(T, cloud.points[static_cast<std::size_t>(i)]);
    const vtkIdType id = points->InsertNextPoint(p.x(), p.y(), p.z());
    verts->InsertNextCell(1, &id);
  }
  auto poly = vtkSmartPointer<vtkPolyData>::New();
  poly->SetPoints(points);
  poly->SetVerts(verts);
  auto actor = actorFor(poly, color);
  actor->GetProperty()->SetPointSize(pointSize);
  actor->GetProperty()->SetRenderPointsAsSpheres(true);
  return actor;
}

vtkSmartPointer<vtkActor> makeCorrespondenceActor(const core::Cloud& source, const core::Cloud& target,
                                                  const std::vector<core::Correspondence>& matches,
                                                  const std::vector<int>& which, const LayoutTransforms& layout,
                                                  std::array<unsigned char, 3> color, float lineWidth) {
  auto points = vtkSmartPointer<vtkPoints>::New();
  auto lines = vtkSmartPointer<vtkCellArray>::New();
  auto add = [&](const core::Correspondence& m) {
    if (m.sourceIndex < 0 || static_cast<std::size_t>(m.sourceIndex) >= source.size() || m.targetIndex < 0 ||
        static_cast<std::size_t>(m.targetIndex) >= target.size())
      return;
    const Eigen::Vector3d a = mapped(layout.T_display_source, source.points[static_cast<std::size_t>(m.sourceIndex)]);
    const Eigen::Vector3d b = mapped(layout.T_display_target, target.points[static_cast<std::size_t>(m.targetIndex)]);
    vtkIdType ids[2] = {points->InsertNextPoint(a.data()), points->InsertNextPoint(b.data())};
    lines->InsertNextCell(2, ids);
  };
  if (which.empty()) {
    for (const auto& m : matches) add(m);
  } else {
    for (int i : which) {
      if (i >= 0 && static_cast<std::size_t>(i) < matches.size()) add(matches[static_cast<std::size_t>(i)]);
    }
  }
  auto poly = vtkSmartPointer<vtkPolyData>::New();
  poly->SetPoints(points);
  poly->SetLines(lines);
  auto actor = actorFor(poly, color);
  actor->GetProperty()->SetLineWidth(lineWidth);
  return actor;
}

vtkSmartPointer<vtkLookupTable> makeErrorLookupTable(double maxErrorM) {
  auto lut = vtkSmartPointer<vtkLookupTable>::New();
  lut->SetNumberOfTableValues(256);
  lut->SetRange(0.0, maxErrorM > 0.0 ? maxErrorM : 1.0);
  for (int i = 0; i < 256; ++i) {
    const auto c = elevationColor(i / 255.0);
    lut->SetTableValue(i, c[0] / 255.0, c[1] / 255.0, c[2] / 255.0, 1.0);
  }
  lut->Build();
  return lut;
}

vtkSmartPointer<vtkActor> makeConsistencyActor(const core::SelfConsistencyResult& result, double cellSizeM, double zM,
                                               vtkLookupTable* lut) {
  auto points = vtkSmartPointer<vtkPoints>::New();
  auto quads = vtkSmartPointer<vtkCellArray>::New();
  auto errors = vtkSmartPointer<vtkDoubleArray>::New();
  errors->SetName("errorM");
  const double h = 0.5 * cellSizeM * 0.95;  // a small gap shows the grid
  for (const auto& c : result.cells) {
    vtkIdType ids[4];
    const double corners[4][2] = {{-h, -h}, {h, -h}, {h, h}, {-h, h}};
    for (int k = 0; k < 4; ++k)
      ids[k] = points->InsertNextPoint(c.center.x() + corners[k][0], c.center.y() + corners[k][1], zM);
    quads->InsertNextCell(4, ids);
    errors->InsertNextValue(c.errorM);
  }
  auto poly = vtkSmartPointer<vtkPolyData>::New();
  poly->SetPoints(points);
  poly->SetPolys(quads);
  poly->GetCellData()->SetScalars(errors);
  auto mapper = vtkSmartPointer<vtkPolyDataMapper>::New();
  mapper->SetInputData(poly);
  mapper->SetLookupTable(lut);
  mapper->SetScalarModeToUseCellData();
  mapper->UseLookupTableScalarRangeOn();
  mapper->ScalarVisibilityOn();
  auto actor = vtkSmartPointer<vtkActor>::New();
  actor->SetMapper(mapper);
  actor->GetProperty()->LightingOff();
  actor->GetProperty()->SetOpacity(0.85);
  return actor;
}

vtkSmartPointer<vtkScalarBarActor> makeScaleBar(vtkLookupTable* lut, const char* title) {
  auto bar = vtkSmartPointer<vtkScalarBarActor>::New();
  bar->SetLookupTable(lut);
  bar->SetTitle(title);
  bar->SetNumberOfLabels(5);
  bar->SetWidth(0.08);
  bar->SetHeight(0.5);
  bar->SetPosition(0.9, 0.25);
  bar->GetLabelTextProperty()->SetFontSize(12);
  bar->GetTitleTextProperty()->SetFontSize(12);
  return bar;
}

void setActorTransform(vtkActor* actor, const Eigen::Isometry3d& T) {
  auto m = vtkSmartPointer<vtkMatrix4x4>::New();
  for (int r = 0; r < 4; ++r) {
    for (int c = 0; c < 4; ++c) m->SetElement(r, c, T.matrix()(r, c));
  }
  actor->SetUserMatrix(m);
}

std::vector<int> complementOf(const std::vector<int>& inliers, std::size_t n) {
  std::vector<int> out;
  std::size_t j = 0;
  for (std::size_t i = 0; i < n; ++i) {
    while (j < inliers.size() && static_cast<std::size_t>(inliers[j]) < i) ++j;
    if (j < inliers.size() && static_cast<std::size_t>(inliers[j]) == i) continue;
    out.push_back(static_cast<int>(i));
  }
  return out;
}

}  // namespace loopscope::widgets
