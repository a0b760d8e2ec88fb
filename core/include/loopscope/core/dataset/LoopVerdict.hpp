#pragma once
// An engineer's verdict on a loop closure's alignment: accepted (it may correct the navigation)
// or rejected, with the alignment it refers to, so a later run with other settings never
// silently changes what was accepted. Stored in manifest.json under the loop closure's
// "verdict" (docs/dataset-format.md); pure functions on a Manifest, like CategoryLabel.
#include <Eigen/Geometry>
#include <optional>
#include <string>

#include "loopscope/core/base/Status.hpp"

namespace loopscope::core {

struct Manifest;

enum class VerdictDecision { Accepted, Rejected };
std::string toString(VerdictDecision d);
std::optional<VerdictDecision> verdictDecisionFromString(const std::string& s);

/// The alignment a verdict was given on.
struct AlignmentRecord {
  Eigen::Isometry3d T_target_source = Eigen::Isometry3d::Identity();
  std::string detector, descriptor, profile;  ///< e.g. ISS, USC, scaled
  std::string coarseMethod, fineMethod;       ///< e.g. teaser, robust-point-to-plane
  std::size_t coarseInliers = 0;
  bool fineValid = false;
  double fineRmsM = 0.0;
  /// Self-consistency error (mean over overlap cells) at T_target_source, metres; < 0: not computed.
  double consistencyErrorM = -1.0;
  /// 6x6 covariance of T_target_source, left perturbation [phi; rho] in the target frame
  /// (FineCovariance.hpp); absent when it could not be estimated.
  std::optional<Eigen::Matrix<double, 6, 6>> covariance;
  double alignmentMs = 0.0;         ///< wall time of the run that produced it
  std::string settingsJson = "{}";  ///< the pipeline settings, verbatim
};

struct LoopVerdict {
  VerdictDecision decision = VerdictDecision::Accepted;
  /// "engineer", or the rule that pre-filled it, e.g. "rule: inliers >= 10, consistency <= 0.05 m".
  std::string decidedBy = "engineer";
  bool reviewed = true;   ///< false for a rule's verdict the engineer has not looked at yet
  std::string decidedAt;  ///< UTC, ISO 8601
  AlignmentRecord alignment;
  bool operator==(const LoopVerdict& o) const;
  bool operator!=(const LoopVerdict& o) const { return !(*this == o); }
};

/// The verdict of loop closure `lcId` (nullopt: none yet); NotFound when there is no such loop closure.
Result<std::optional<LoopVerdict>> verdictOf(const Manifest& manifest, const std::string& lcId);
/// Sets (or with nullopt clears) the verdict of `lcId` in memory.
Status applyVerdict(Manifest& manifest, const std::string& lcId, const std::optional<LoopVerdict>& verdict);

struct VerdictProgress {
  int accepted = 0, rejected = 0, unreviewed = 0, total = 0;
};
VerdictProgress verdictProgress(const Manifest& manifest);

/// Now, UTC, ISO 8601 to the second ("2026-12-17T16:20:05Z").
std::string utcTimestamp();

}  // namespace loopscope::core
