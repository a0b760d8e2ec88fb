#include "loopscope/core/dataset/LoopVerdict.hpp"

#include <cmath>
#include <ctime>

#include "dataset/VerdictJson.hpp"
#include "loopscope/core/dataset/Dataset.hpp"

namespace loopscope::core {
using json_util::json;

std::string toString(VerdictDecision d) {
  return d == VerdictDecision::Accepted ? "accepted" : "rejected";
}

std::optional<VerdictDecision> verdictDecisionFromString(const std::string& s) {
  if (s == "accepted") return VerdictDecision::Accepted;
  if (s == "rejected") return VerdictDecision::Rejected;
  return std::nullopt;
}

bool LoopVerdict::operator==(const LoopVerdict& o) const {
  // The serialised form is the identity: what the manifest would store.
  return verdictToJson(*this) == verdictToJson(o);
}

Result<std::optional<LoopVerdict>> verdictOf(const Manifest& manifest, const std::string& lcId) {
  const LoopClosure* lc = manifest.findLoopClosure(lcId);
  if (!lc) return makeError(ErrorCode::NotFound, "no loop closure '" + lcId + "' in the manifest");
  return lc->verdict;
}

Status applyVerdict(Manifest& manifest, const std::string& lcId, const std::optional<LoopVerdict>& verdict) {
  LoopClosure* lc = manifest.findLoopClosure(lcId);
  if (!lc) return makeError(ErrorCode::NotFound, "no loop closure '" + lcId + "' in the manifest");
  if (verdict && !verdict->alignment.T_target_source.matrix().allFinite())
    return makeError(ErrorCode::InvalidInput, "loop closure '" + lcId + "': the verdict's pose is not finite");
  lc->verdict = verdict;
  return Status::ok();
}

VerdictProgress verdictProgress(const Manifest& manifest) {
  VerdictProgress p;
  p.total = int(manifest.loopClosures.size());
  for (const auto& lc : manifest.loopClosures) {
    if (!lc.verdict) continue;
    (lc.verdict->decision == VerdictDecision::Accepted ? p.accepted : p.rejected)++;
    if (!lc.verdict->reviewed) ++p.unreviewed;
  }
  return p;
}

std::string utcTimestamp() {
  const std::time_t now = std::time(nullptr);
  std::tm tm{};
  char buf[32] = "";
  if (gmtime_r(&now, &tm)) std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return buf;
}

json verdictToJson(const LoopVerdict& v) {
  const AlignmentRecord& a = v.alignment;
  json align = {{"T_target_source", json_util::poseToJson(a.T_target_source)},
                {"detector", a.detector},
                {"descriptor", a.descriptor},
                {"profile", a.profile},
                {"coarse_method", a.coarseMethod},
                {"fine_method", a.fineMethod},
                {"coarse_inliers", a.coarseInliers},
                {"fine_valid", a.fineValid},
                {"fine_rms_m", a.fineRmsM},
                {"consistency_error_m", a.consistencyErrorM},
                {"alignment_ms", a.alignmentMs}};
  if (a.covariance) {
    json rows = json::array();
    for (int r = 0; r < 6; ++r) {
      json row = json::array();
      for (int c = 0; c < 6; ++c) row.push_back((*a.covariance)(r, c));
      rows.push_back(row);
    }
    align["covariance"] = rows;
  }
  const json settings = json::parse(a.settingsJson, nullptr, false);
  align["settings"] = settings.is_object() ? settings : json::object();
  return {{"decision", toString(v.decision)},
          {"decided_by", v.decidedBy},
          {"reviewed", v.reviewed},
          {"decided_at", v.decidedAt},
          {"alignment", align}};
}

std::optional<LoopVerdict> verdictFromJson(const json& j, std::string& why) {
  if (!j.is_object()) return why = "must be an object", std::nullopt;
  LoopVerdict v;
  const std::string decision = j.value("decision", "");
  const auto d = verdictDecisionFromString(decision);
  if (!d) return why = "decision '" + decision + "' is not 'accepted' or 'rejected'", std::nullopt;
  v.decision = *d;
  if (!j.contains("alignment") || !j["alignment"].is_object()) return why = "needs an 'alignment' object", std::nullopt;
  const json& a = j["alignment"];
  if (!a.contains("T_target_source")) return why = "alignment needs T_target_source", std::nullopt;
  auto T = json_util::poseFromJson(a["T_target_source"], why);
  if (!T) return why = "alignment.T_target_source: " + why, std::nullopt;
  try {
    v.decidedBy = j.value("decided_by", "engineer");
    v.reviewed = j.value("reviewed", true);
    v.decidedAt = j.value("decided_at", "");
    AlignmentRecord& r = v.alignment;
    r.T_target_source = *T;
    r.detector = a.value("detector", "");
    r.descriptor = a.value("descriptor", "");
    r.profile = a.value("profile", "");
    r.coarseMethod = a.value("coarse_method", "");
    r.fineMethod = a.value("fine_method", "");
    r.coarseInliers = a.value("coarse_inliers", std::size_t{0});
    r.fineValid = a.value("fine_valid", false);
    r.fineRmsM = a.value("fine_rms_m", 0.0);
    r.consistencyErrorM = a.value("consistency_error_m", -1.0);
    r.alignmentMs = a.value("alignment_ms", 0.0);
    if (a.contains("settings") && a["settings"].is_object()) r.settingsJson = a["settings"].dump();
    if (a.contains("covariance") && !a["covariance"].is_null()) {
      const json& c = a["covariance"];
      if (!c.is_array() || c.size() != 6) return why = "alignment.covariance must be 6 rows of 6 numbers", std::nullopt;
      Eigen::Matrix<double, 6, 6> C;
      for (int row = 0; row < 6; ++row) {
        if (!c[row].is_array() || c[row].size() != 6)
          return why = "alignment.covariance must be 6 rows of 6 numbers", std::nullopt;
        for (int col = 0; col < 6; ++col) {
          if (!c[row][col].is_number()) return why = "alignment.covariance holds a non-number", std::nullopt;
          C(row, col) = c[row][col].get<double>();
        }
      }
      if (!C.allFinite() || (C - C.transpose()).cwiseAbs().maxCoeff() > 1e-9 * std::max(1.0, C.cwiseAbs().maxCoeff()))
        return why = "alignment.covariance must be finite and symmetric", std::nullopt;
      r.covariance = C;
    }
  } catch (const json::exception& e) {
    return why = std::string("a field has the wrong type (") + e.what() + ")", std::nullopt;
  }
  return v;
}

}  // namespace loopscope::core
