#include "loopscope/core/features/FeatureSettings.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <type_traits>

#include "base/JsonUtil.hpp"
#include "base/ParameterVisitors.hpp"
#include "loopscope/core/features/FeatureMatching.hpp"

namespace loopscope::core {
namespace {
using nlohmann::json;
using namespace parameter_visitors;
constexpr double kBig = 1e6;

// One visitor describes every parameter once; the GUI list, setParameter and JSON all use it.
// v(name, field, min, max, description)
// The settings that are a single radius (normals, the PFH family).
template <class S, class V>
void visitRadius(S& s, V& v, const char* description) {
  v("radiusM", s.radiusM, 1e-6, kBig, description);
}
template <class V>
void visit(NormalSettings& s, V& v) {
  visitRadius(s, v, "normal estimation radius, metres (PCL tutorial: 0.03)");
}
template <class V>
void visit(IssSettings& s, V& v) {
  v("salientRadiusM", s.salientRadiusM, 1e-6, kBig, "scatter-matrix radius, metres (PCL default 0.0001)");
  v("nonMaxRadiusM", s.nonMaxRadiusM, 1e-6, kBig, "non-maximum suppression radius, metres");
  v("gamma21", s.gamma21, 0.0, 1.0, "upper bound of lambda2/lambda1 (PCL default 0.975)");
  v("gamma32", s.gamma32, 0.0, 1.0, "upper bound of lambda3/lambda2 (PCL default 0.975)");
  v("minNeighbors", s.minNeighbors, 1, 100000, "minimum neighbours in the salient radius (PCL default 5)");
}
// Harris3D (and its Noble / Lowe / Tomasi / Curvature responses) and Harris6D share one list.
// Harris6D runs single-threaded: PCL 1.13's parallel response loop breaks its non-maximum step.
template <class H, class V>
std::enable_if_t<std::is_same_v<H, Harris3DSettings> || std::is_same_v<H, Harris6DSettings>> visit(H& s, V& v) {
  v("radiusM", s.radiusM, 1e-6, kBig, "neighbourhood radius, metres (PCL default 0.01)");
  v("threshold", s.threshold, -kBig, kBig, "minimum response of a corner (PCL default 0)");
  v("nonMaxSuppression", s.nonMaxSuppression, 0, 1, "keep only local maxima (PCL default on)");
  v("refine", s.refine, 0, 1, "refine corner positions (PCL default on); mapped back to the nearest point");
}
template <class V>
void visit(SiftSettings& s, V& v) {
  v("minScaleM", s.minScaleM, 1e-6, kBig, "smallest scale, metres (PCL tutorial 0.01)");
  v("octaves", s.octaves, 1, 16, "number of octaves (PCL tutorial 3)");
  v("scalesPerOctave", s.scalesPerOctave, 1, 16, "scales per octave (PCL tutorial 4)");
  v("minContrast", s.minContrast, -kBig, kBig, "minimum DoG contrast (PCL tutorial 0.001)");
  v("intensitySource", s.intensitySource, 0, 2, "0 auto (colour if both clouds have it, else z), 1 colour, 2 height z");
}
template <class V>
void visit(SusanSettings& s, V& v) {
  v("radiusM", s.radiusM, 1e-6, kBig, "USAN radius, metres (PCL default 0.01)");
  v("distanceThreshold", s.distanceThreshold, 0.0, kBig, "nucleus-centroid distance, metres (PCL default 0.001)");
  v("angularThreshold", s.angularThreshold, 0.0, 2.0, "1 - cos of the normal angle (PCL default 0.0001)");
  v("intensityThreshold", s.intensityThreshold, 0.0, 255.0, "grey-level difference (PCL default 7)");
  v("nonMaxSuppression", s.nonMaxSuppression, 0, 1, "keep only local maxima (PCL default on)");
  v("geometricValidation", s.geometricValidation, 0, 1, "geometric validation (PCL default off)");
}
template <class V>
void visit(PfhSettings& s, V& v) {
  visitRadius(s, v, "neighbourhood radius, metres (PCL tutorial 0.05)");
}
template <class V>
void visit(ShotSettings& s, V& v) {
  v("radiusM", s.radiusM, 1e-6, kBig, "support radius, metres (PCL tutorial 0.02)");
  v("lrfRadiusM", s.lrfRadiusM, 0.0, kBig, "reference-frame radius, metres; 0 = support radius");
}
template <class V>
void visit(ShapeContextSettings& s, V& v) {
  v("radiusM", s.radiusM, 1e-6, kBig, "outer radius, metres (PCL default 2.5)");
  v("minRadiusM", s.minRadiusM, 1e-6, kBig, "inner radius, metres (PCL default 0.1)");
  v("pointDensityRadiusM", s.pointDensityRadiusM, 1e-6, kBig, "density radius, metres (PCL default 0.2)");
  v("seed", s.seed, 0, std::numeric_limits<int>::max(), "seed of the x-axis generator (PCL: 12345)");
}
template <class V>
void visit(UscSettings& s, V& v) {
  v("radiusM", s.radiusM, 1e-6, kBig, "outer radius, metres (PCL default 2.0)");
  v("minRadiusM", s.minRadiusM, 1e-6, kBig, "inner radius, metres (PCL default 0.1)");
  v("pointDensityRadiusM", s.pointDensityRadiusM, 1e-6, kBig, "density radius, metres (PCL default 0.1)");
  v("localRadiusM", s.localRadiusM, 1e-6, kBig, "reference-frame radius, metres (PCL default 2.0)");
}
template <class V>
void visit(MatchSettings& s, V& v) {
  v("mutualOnly", s.mutualOnly, 0, 1, "keep only mutual nearest neighbours");
  v("ratio", s.ratio, 0.0, 1.0, "Lowe ratio d1/d2 upper bound; 1 = off");
  v("kdTreeMaxDim", s.kdTreeMaxDim, 0, 100000, "exact KD-tree up to this dimension, brute force above");
}

template <class V>
bool visitGroup(FeatureSettings& s, const std::string& g, V& v) {
  if (g == "normals")
    visit(s.normals, v);
  else if (g == "ISS")
    visit(s.iss, v);
  else if (g == "Harris3D")
    visit(s.harris3d, v);
  else if (g == "Noble3D")
    visit(s.noble3d, v);
  else if (g == "Lowe3D")
    visit(s.lowe3d, v);
  else if (g == "Tomasi3D")
    visit(s.tomasi3d, v);
  else if (g == "Curvature3D")
    visit(s.curvature3d, v);
  else if (g == "Harris6D")
    visit(s.harris6d, v);
  else if (g == "SIFT3D")
    visit(s.sift, v);
  else if (g == "SUSAN3D")
    visit(s.susan, v);
  else if (g == "PFH")
    visit(s.pfh, v);
  else if (g == "PFHRGB")
    visit(s.pfhrgb, v);
  else if (g == "FPFH")
    visit(s.fpfh, v);
  else if (g == "SHOT")
    visit(s.shot, v);
  else if (g == "CSHOT")
    visit(s.cshot, v);
  else if (g == "3DSC")
    visit(s.sc3d, v);
  else if (g == "USC")
    visit(s.usc, v);
  else if (g == "matching")
    visit(s.matching, v);
  else if (g == "general")
    v("threads", s.threads, 0, 1024, "worker threads; 0 = all cores");
  else
    return false;
  return true;
}

}  // namespace

std::string toString(FeatureProfile profile) {
  return profile == FeatureProfile::Scaled ? "scaled" : "pcl-defaults";
}

Result<FeatureProfile> featureProfileFromString(const std::string& name) {
  if (name == "scaled") return FeatureProfile::Scaled;
  if (name == "pcl-defaults") return FeatureProfile::PclDefaults;
  return makeError(ErrorCode::InvalidInput, "unknown feature profile '" + name + "' (valid: pcl-defaults, scaled)");
}

FeatureSettings FeatureSettings::pclDefaults() {
  return FeatureSettings{};
}

FeatureSettings FeatureSettings::scaled(double r) {
  FeatureSettings s;
  s.profile = FeatureProfile::Scaled;
  s.resolutionM = r;
  // Multiples of the resolution r (0.05 m voxels -> metres in brackets). Normals over ~28
  // neighbours; detectors at 4-6 r (ISS: the values of Zhong / PCL's ISS tutorial); descriptors
  // large enough to see a rock (~1 m across) but not the whole 5 m submap. The descriptor
  // radii were raised from 10 r (PFH 5 r) after measuring against ground truth on the demo
  // survey (docs/study.md, "Why so few successes"): at 10 r, 4-7 of ~90 ISS + SHOT matches
  // were true; at 15 r twice as many on structured scenes.
  s.normals.radiusM = 3 * r;     // 0.15
  s.iss.salientRadiusM = 6 * r;  // 0.30
  s.iss.nonMaxRadiusM = 4 * r;   // 0.20
  for (auto* h : {&s.harris3d, &s.noble3d, &s.lowe3d, &s.tomasi3d, &s.curvature3d}) h->radiusM = 4 * r;
  s.harris6d.radiusM = 4 * r;  // 0.20
  s.sift.minScaleM = 2 * r;    // 0.10, octaves 0.1 .. 0.8
  s.sift.octaves = 4;
  s.sift.scalesPerOctave = 4;
  s.sift.minContrast = 0.0;
  s.susan.radiusM = 4 * r;                                         // 0.20
  s.susan.distanceThreshold = 0.5 * r;                             // centroid offset > r/2
  s.susan.angularThreshold = 1.0 - std::cos(15.0 * M_PI / 180.0);  // normals within 15 deg
  s.pfh.radiusM = s.pfhrgb.radiusM = 8 * r;                        // 0.40 (PFH is O(k^2))
  s.fpfh.radiusM = 8 * r;                                          // 0.40
  s.shot.radiusM = s.cshot.radiusM = 15 * r;                       // 0.75
  s.sc3d.radiusM = 15 * r;                                         // 0.75
  s.sc3d.minRadiusM = r;
  s.sc3d.pointDensityRadiusM = 2 * r;
  s.usc.radiusM = 15 * r;
  s.usc.minRadiusM = r;
  s.usc.pointDensityRadiusM = 2 * r;
  s.usc.localRadiusM = 15 * r;
  return s;
}

FeatureSettings FeatureSettings::forProfile(FeatureProfile profile, double resolutionM) {
  return profile == FeatureProfile::Scaled ? scaled(resolutionM) : pclDefaults();
}

std::vector<std::string> FeatureSettings::parameterGroups() {
  return {"general",     "normals",  "ISS",    "Harris3D", "Noble3D", "Lowe3D", "Tomasi3D",
          "Curvature3D", "Harris6D", "SIFT3D", "SUSAN3D",  "PFH",     "PFHRGB", "FPFH",
          "SHOT",        "CSHOT",    "3DSC",   "USC",      "matching"};
}

std::vector<Parameter> FeatureSettings::parameters(const std::string& group) const {
  Describe d;
  visitGroup(const_cast<FeatureSettings&>(*this), group, d);  // Describe only reads
  return d.out;
}

Status FeatureSettings::checkRanges() const {
  for (const auto& group : parameterGroups()) {
    for (const auto& q : parameters(group)) {
      if (q.value < q.min || q.value > q.max || !std::isfinite(q.value)) {
        return makeError(ErrorCode::InvalidInput, "feature settings: " + group + "." + q.name + " = " +
                                                      std::to_string(q.value) + " (from resolutionM " +
                                                      std::to_string(resolutionM) + ") is outside " +
                                                      std::to_string(q.min) + ".." + std::to_string(q.max) +
                                                      "; a resolution is a point spacing in metres");
      }
    }
  }
  return Status::ok();
}

Status FeatureSettings::setParameter(const std::string& group, const std::string& name, double value) {
  Assign a{name, value};
  if (!visitGroup(*this, group, a)) {
    return makeError(ErrorCode::InvalidInput,
                     "unknown parameter group '" + group + "' (valid: " + joined(parameterGroups()) + ")");
  }
  if (!a.found) {
    std::vector<std::string> names;
    for (const auto& p : parameters(group)) names.push_back(p.name);
    return makeError(ErrorCode::InvalidInput,
                     "unknown parameter '" + name + "' of " + group + " (valid: " + joined(names) + ")");
  }
  if (!a.status) return makeError(ErrorCode::InvalidInput, group + "." + a.status.message());
  return a.status;
}

std::string FeatureSettings::toJson() const {
  json j;
  j["profile"] = toString(profile);
  j["resolutionM"] = resolutionM;
  auto& self = const_cast<FeatureSettings&>(*this);  // ToJson only reads
  for (const auto& g : parameterGroups()) {
    json group = json::object();
    ToJson t{group};
    visitGroup(self, g, t);
    j[g] = group;
  }
  return j.dump(2);
}

Result<FeatureSettings> FeatureSettings::fromJson(const std::string& text) {
  return json_util::guardJson("feature settings", [&]() -> Result<FeatureSettings> {
    if (Status st = json_util::checkJsonDepth(text, "feature settings"); !st) return st;
    json j;
    try {
      j = json::parse(text);
    } catch (const std::exception& e) {
      return makeError(ErrorCode::InvalidInput, std::string("feature settings: not JSON: ") + e.what());
    }
    if (!j.is_object()) return makeError(ErrorCode::InvalidInput, "feature settings: expected a JSON object");
    FeatureSettings s;
    double res = j.value("resolutionM", 0.0);
    if (j.contains("profile")) {
      if (!j["profile"].is_string())
        return makeError(ErrorCode::InvalidInput, "feature settings: profile must be a string");
      auto p = featureProfileFromString(j["profile"].get<std::string>());
      if (!p) return p.status();
      if (*p == FeatureProfile::Scaled && !(res > 0.0)) {
        return makeError(ErrorCode::InvalidInput, "feature settings: profile 'scaled' needs resolutionM > 0");
      }
      s = forProfile(*p, res);
      // The profile's radii are multiples of resolutionM: each must be a value the parameter
      // takes (fuzz_settings: resolutionM 2.2e12 was read, and the settings it wrote were refused).
      if (Status st = s.checkRanges(); !st) return st;
    }
    for (auto it = j.begin(); it != j.end(); ++it) {
      if (it.key() == "profile" || it.key() == "resolutionM") continue;
      if (!it->is_object())
        return makeError(ErrorCode::InvalidInput, "feature settings: '" + it.key() + "' must be an object");
      for (auto p = it->begin(); p != it->end(); ++p) {
        if (!p->is_number() && !p->is_boolean()) {
          return makeError(ErrorCode::InvalidInput,
                           "feature settings: " + it.key() + "." + p.key() + " must be a number or bool");
        }
        const double v = p->is_boolean() ? (p->get<bool>() ? 1.0 : 0.0) : p->get<double>();
        if (Status st = s.setParameter(it.key(), p.key(), v); !st) {
          return makeError(ErrorCode::InvalidInput, "feature settings: " + st.message());
        }
      }
    }
    return s;
  });
}

std::vector<std::string> featureCostWarnings(const FeatureSettings& s, const std::string& detector,
                                             const std::string& descriptor, double resolutionM, std::size_t points) {
  std::vector<std::string> out;
  if (!(resolutionM > 0.0) || points == 0) return out;
  const auto check = [&](const std::string& group, double perPoints) {
    for (const auto& p : s.parameters(group)) {
      const bool radius = p.name == "radiusM" || p.name == "salientRadiusM" || p.name == "minScaleM";
      if (!radius || !(p.value > 0.0)) continue;
      const double ratio = p.value / resolutionM;
      const double visits = perPoints * double(points) * M_PI * ratio * ratio;
      char text[320];
      if (ratio < 1.0) {
        std::snprintf(text, sizeof text,
                      "%s.%s = %g m is below the cloud resolution (%.3g m): almost no neighbours, so expect "
                      "nothing (profile 'scaled' sets radii from the resolution)",
                      group.c_str(), p.name.c_str(), p.value, resolutionM);
        out.emplace_back(text);
      } else if (visits > 1e8) {
        std::snprintf(text, sizeof text,
                      "%s.%s = %g m is %.0f x the cloud resolution (%.3g m): about %.0f neighbours a point, %.1e "
                      "in all; expect tens of seconds or more (profile 'scaled' sets radii from the resolution)",
                      group.c_str(), p.name.c_str(), p.value, ratio, resolutionM, M_PI * ratio * ratio, visits);
        out.emplace_back(text);
      }
    }
  };
  check("normals", 1.0);
  if (auto d = canonicalDetectorName(detector)) check(*d, 1.0);
  if (auto d = canonicalDescriptorName(descriptor)) check(*d, 0.1);
  return out;
}

}  // namespace loopscope::core
