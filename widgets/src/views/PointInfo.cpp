#include "loopscope/widgets/views/PointInfo.hpp"

#include <algorithm>

namespace loopscope::widgets {

QString describePoint(const PipelineInputs& inputs, const std::optional<KeypointPair>& keypoints,
                      const std::vector<core::Correspondence>& matches, const std::optional<core::CoarseResult>& coarse,
                      bool source, int index) {
  const core::Cloud& c = source ? inputs.source : inputs.target;
  if (index < 0 || static_cast<std::size_t>(index) >= c.size()) return {};
  const auto& p = c.points[static_cast<std::size_t>(index)];
  QString text = QString("%1 point %2: (%3, %4, %5) m")
                     .arg(source ? "source" : "target")
                     .arg(index)
                     .arg(p.x(), 0, 'f', 3)
                     .arg(p.y(), 0, 'f', 3)
                     .arg(p.z(), 0, 'f', 3);
  const Eigen::Vector3d& offset = source ? inputs.sourceOffset : inputs.targetOffset;
  if (!offset.isZero()) {
    // The dataset stores survey coordinates shifted (docs/import.md): the original frame too.
    const Eigen::Vector3d o = p.cast<double>() + offset;
    text += QString(", in the original frame (%1, %2, %3) m")
                .arg(o.x(), 0, 'f', 3)
                .arg(o.y(), 0, 'f', 3)
                .arg(o.z(), 0, 'f', 3);
  }
  if (keypoints) {
    const auto& k = source ? keypoints->source : keypoints->target;
    const auto it = std::lower_bound(k.indices.begin(), k.indices.end(), index);  // ascending
    if (it != k.indices.end() && *it == index) {
      const auto j = static_cast<std::size_t>(it - k.indices.begin());
      text += QString("; keypoint, response %1").arg(j < k.responses.size() ? k.responses[j] : 0.f, 0, 'g', 4);
    }
  }
  bool isKeypoint = false;
  if (keypoints) {
    const auto& k = source ? keypoints->source : keypoints->target;
    isKeypoint = std::binary_search(k.indices.begin(), k.indices.end(), index);
  }
  bool matched = false;
  for (std::size_t m = 0; m < matches.size(); ++m) {
    const auto& cm = matches[m];
    if ((source ? cm.sourceIndex : cm.targetIndex) != index) continue;
    matched = true;
    const bool inlier =
        coarse && std::binary_search(coarse->finalInliers.begin(), coarse->finalInliers.end(), static_cast<int>(m));
    text += QString("; matched to %1 point %2, descriptor distance %3%4")
                .arg(source ? "target" : "source")
                .arg(source ? cm.targetIndex : cm.sourceIndex)
                .arg(cm.distance, 0, 'g', 4)
                .arg(coarse ? (inlier ? " (coarse inlier)" : " (outlier)") : "");
    break;
  }
  // A keypoint with no line: say why there is no descriptor distance.
  if (isKeypoint && !matched)
    text += matches.empty() ? "; not matched yet (run Describe and Match)" : "; no mutual descriptor match";
  return text;
}

}  // namespace loopscope::widgets
