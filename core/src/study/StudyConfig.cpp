#include "loopscope/core/study/StudyConfig.hpp"

#include <cmath>
#include <map>

#include "base/JsonUtil.hpp"
#include "loopscope/core/features/FeatureMatching.hpp"
#include "loopscope/core/features/FeatureSettings.hpp"

namespace loopscope::core::study {

using json_util::json;

const std::vector<std::string>& studyDetectors() {
  static const std::vector<std::string> names{"ISS",         "Harris3D", "Lowe3D", "Tomasi3D",
                                              "Curvature3D", "Harris6D", "SIFT3D", "SUSAN3D"};
  return names;
}

const std::vector<std::string>& studyDescriptors() {
  static const std::vector<std::string> names{"PFH", "PFHRGB", "SHOT", "CSHOT", "3DSC", "USC"};
  return names;
}

namespace {

std::vector<double> steps(double first, double last, double step) {
  std::vector<double> v;
  const int n = static_cast<int>(std::lround((last - first) / step));
  for (int i = 0; i <= n; ++i) v.push_back(first + step * i);
  return v;
}

template <class T>
Status read(const json& j, const char* key, T& out) {
  if (!j.contains(key)) return Status::ok();
  try {
    out = j.at(key).get<T>();
  } catch (const std::exception&) {
    return makeError(ErrorCode::InvalidInput, std::string("study config: '") + key + "' has the wrong type");
  }
  return Status::ok();
}

Status canonicalList(std::vector<std::string>& names, bool detectors) {
  for (auto& n : names) {
    auto c = detectors ? canonicalDetectorName(n) : canonicalDescriptorName(n);
    if (!c) return makeError(ErrorCode::InvalidInput, "study config: " + c.status().message());
    n = *c;
  }
  if (names.empty()) {
    return makeError(ErrorCode::InvalidInput,
                     std::string("study config: empty ") + (detectors ? "detectors" : "descriptors") + " list");
  }
  return Status::ok();
}

/// The study's success criterion where a config does not set one (docs/study.md, "The success
/// criterion"): the paper's reading, enough inliers *and* agreement with its GPS-aided DVL-INS
/// prior. The prior gate follows from that navigation's error, not from the results: GNSS fixes
/// of 0.3 m (1 sigma per axis) give the relative pose of two passes 0.42 m per axis, whose 99.9 %
/// horizontal bound is 1.6 m, so 2 m accepts every prior-consistent estimate; 5 deg is far
/// above the aided heading error. Among the settings measured on the diagnostic subset (paper
/// preset v3), 5 inliers with that gate made the most correct successes at a false-positive
/// rate of 1 %; without the gate 5 inliers claimed 15 % wrong successes. A config sets any of
/// the three ("maxRotationVsPriorDeg": 0 switches the gate off, e.g. for dead-reckoned data).
const std::map<std::string, double>& studySuccessDefaults() {
  static const std::map<std::string, double> d = {
      {"minInliers", 5}, {"maxRotationVsPriorDeg", 5.0}, {"maxTranslationVsPriorM", 2.0}};
  return d;
}

/// "coarse" / "fine" objects (AlignmentOverrides), and the keys of earlier configs:
/// coarseNoiseBoundM and coarseMinInliers at the top level, fine.maxCorrespondenceDistanceM = 0,
/// all meaning "automatic" when 0.
Status readAlignment(const json& j, AlignmentOverrides& out) {
  json success(studySuccessDefaults());
  if (j.contains("success") && j["success"].is_object()) {
    success.update(j["success"]);
  } else if (j.contains("success")) {
    success = j["success"];  // refused below with the parser's message
  }
  json a = {
      {"coarse", j.value("coarse", json::object())}, {"fine", j.value("fine", json::object())}, {"success", success}};
  for (const char* legacy : {"coarseNoiseBoundM", "coarseMinInliers"}) {
    if (!j.contains(legacy)) continue;
    if (!j[legacy].is_number()) {
      return makeError(ErrorCode::InvalidInput, std::string("study config: '") + legacy + "' must be a number");
    }
    const bool bound = std::string(legacy) == "coarseNoiseBoundM";
    if (j[legacy].get<double>() != 0.0)
      a[bound ? "coarse" : "success"][bound ? "noiseBoundM" : "minInliers"] = j[legacy];
  }
  if (a["fine"].is_object() && a["fine"].contains("maxCorrespondenceDistanceM") &&
      a["fine"]["maxCorrespondenceDistanceM"] == 0) {
    a["fine"].erase("maxCorrespondenceDistanceM");
  }
  auto o = AlignmentOverrides::fromJson(a.dump(), "study config");
  if (!o) return o.status();
  out = *o;
  return Status::ok();
}

}  // namespace

StudyConfig StudyConfig::defaults() {
  StudyConfig c;
  c.detectors = studyDetectors();
  c.descriptors = studyDescriptors();
  c.repeatability.rotationsDeg = steps(0.0, 180.0, 10.0);
  c.repeatability.noiseSigmasM = steps(0.0, 0.05, 0.005);
  c.alignment.success = studySuccessDefaults();
  return c;
}

std::string StudyConfig::toJson() const {
  json j;
  j["detectors"] = detectors;
  j["descriptors"] = descriptors;
  j["profile"] = profile;
  j["resolutionM"] = resolutionM;
  j["featureSettings"] = featureSettingsJson.empty() ? json(nullptr) : json::parse(featureSettingsJson);
  j["featuresRunFine"] = featuresRunFine;
  const json a = json::parse(alignment.toJson());
  j["coarse"] = a["coarse"];
  j["fine"] = a["fine"];
  j["success"] = a["success"];
  j["pipeline"] = {{"enabled", pipelineEnabled},
                   {"detector", pipelineDetector},
                   {"descriptor", pipelineDescriptor},
                   {"consistencyCellM", consistencyCellM}};
  j["repeatability"] = {{"enabled", repeatability.enabled},
                        {"rotationsDeg", repeatability.rotationsDeg},
                        {"noiseSigmasM", repeatability.noiseSigmasM},
                        {"epsilonM", repeatability.epsilonM},
                        {"seed", repeatability.seed},
                        {"submaps", repeatability.submaps}};
  return j.dump(2);
}

Result<StudyConfig> StudyConfig::fromJson(const std::string& text) {
  return json_util::guardJson("study config", [&]() -> Result<StudyConfig> {
    if (Status st = json_util::checkJsonDepth(text, "study config"); !st) return st;
    json j;
    try {
      j = json_util::parseEdited(text);
    } catch (const std::exception& e) {
      return makeError(ErrorCode::InvalidInput, std::string("study config: not JSON: ") + e.what());
    }
    if (!j.is_object()) return makeError(ErrorCode::InvalidInput, "study config: expected a JSON object");
    if (Status st = json_util::checkKnownKeys(
            j,
            {"detectors", "descriptors", "profile", "resolutionM", "featureSettings", "featuresRunFine", "coarse",
             "fine", "success", "pipeline", "repeatability", "coarseNoiseBoundM", "coarseMinInliers"},
            "study config");
        !st)
      return st;
    for (const char* group : {"coarse", "fine", "success", "pipeline", "repeatability"}) {
      if (j.contains(group) && !j[group].is_object())
        return makeError(ErrorCode::InvalidInput,
                         std::string("study config: '") + group + "' must be an object, e.g. \"" + group + "\": {...}");
    }
    StudyConfig c = defaults();
    for (Status st :
         {read(j, "detectors", c.detectors), read(j, "descriptors", c.descriptors), read(j, "profile", c.profile),
          read(j, "resolutionM", c.resolutionM), read(j, "featuresRunFine", c.featuresRunFine)}) {
      if (!st) return st;
    }
    if (j.contains("featureSettings") && !j["featureSettings"].is_null()) {
      c.featureSettingsJson = j["featureSettings"].dump();
      auto fs = FeatureSettings::fromJson(c.featureSettingsJson);
      if (!fs) return makeError(ErrorCode::InvalidInput, "study config: " + fs.status().message());
      c.featureSettingsJson = json::parse(fs->toJson()).dump();
    }
    if (Status st = readAlignment(j, c.alignment); !st) return st;
    if (j.contains("pipeline")) {
      const json& p = j["pipeline"];
      if (Status st = json_util::checkKnownKeys(p, {"enabled", "detector", "descriptor", "consistencyCellM"},
                                                "study config: pipeline");
          !st)
        return st;
      for (Status st : {read(p, "enabled", c.pipelineEnabled), read(p, "detector", c.pipelineDetector),
                        read(p, "descriptor", c.pipelineDescriptor), read(p, "consistencyCellM", c.consistencyCellM)}) {
        if (!st) return st;
      }
    }
    if (j.contains("repeatability")) {
      const json& r = j["repeatability"];
      if (Status st =
              json_util::checkKnownKeys(r, {"enabled", "rotationsDeg", "noiseSigmasM", "epsilonM", "seed", "submaps"},
                                        "study config: repeatability");
          !st)
        return st;
      auto& rs = c.repeatability;
      for (Status st : {read(r, "enabled", rs.enabled), read(r, "rotationsDeg", rs.rotationsDeg),
                        read(r, "noiseSigmasM", rs.noiseSigmasM), read(r, "epsilonM", rs.epsilonM),
                        read(r, "seed", rs.seed), read(r, "submaps", rs.submaps)}) {
        if (!st) return st;
      }
      if (r.contains("seed") && !(r["seed"].is_number_unsigned() && r["seed"].get<std::uint64_t>() <= 0xffffffffull))
        return makeError(ErrorCode::InvalidInput,
                         "study config: repeatability.seed must be a whole number 0..4294967295");
      if (!(rs.epsilonM > 0.0) || !std::isfinite(rs.epsilonM))
        return makeError(ErrorCode::InvalidInput, "study config: repeatability.epsilonM must be a number > 0");
      for (double deg : rs.rotationsDeg) {
        if (!std::isfinite(deg) || std::abs(deg) > 360.0)
          return makeError(ErrorCode::InvalidInput, "study config: repeatability.rotationsDeg must lie in -360..360");
      }
      for (double sigma : rs.noiseSigmasM) {
        if (!std::isfinite(sigma) || sigma < 0.0)
          return makeError(ErrorCode::InvalidInput, "study config: repeatability.noiseSigmasM must be >= 0 (metres)");
      }
    }
    if (Status st = canonicalList(c.detectors, true); !st) return st;
    if (Status st = canonicalList(c.descriptors, false); !st) return st;
    auto pd = canonicalDetectorName(c.pipelineDetector);
    if (!pd) return makeError(ErrorCode::InvalidInput, "study config: pipeline: " + pd.status().message());
    c.pipelineDetector = *pd;
    auto pf = canonicalDescriptorName(c.pipelineDescriptor);
    if (!pf) return makeError(ErrorCode::InvalidInput, "study config: pipeline: " + pf.status().message());
    c.pipelineDescriptor = *pf;
    if (auto p = featureProfileFromString(c.profile); !p) {
      return makeError(ErrorCode::InvalidInput, "study config: " + p.status().message());
    }
    if (!(c.resolutionM >= 0.0) || !std::isfinite(c.resolutionM))
      return makeError(ErrorCode::InvalidInput, "study config: resolutionM must be a number >= 0 (0 = measured)");
    if (c.resolutionM > 0.0) {
      if (Status st = FeatureSettings::scaled(c.resolutionM).checkRanges(); !st)
        return makeError(ErrorCode::InvalidInput, "study config: " + st.message());
    }
    if (!(c.consistencyCellM > 0.0) || !std::isfinite(c.consistencyCellM))
      return makeError(ErrorCode::InvalidInput,
                       "study config: pipeline.consistencyCellM must be a number > 0 (metres)");
    return c;
  });
}

}  // namespace loopscope::core::study
