// The feature pipeline: names, dispatch to the PCL backends, dropping invalid descriptors.
// matchFeatures() lives in FeatureCache.cpp. No PCL here.
#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstring>
#include <map>

#include "features/DetectorNeighbours.hpp"
#include "features/pcl/FeatureBackends.hpp"
#include "loopscope/core/cloud/CloudOps.hpp"
#include "loopscope/core/features/FeatureMatching.hpp"

namespace loopscope::core {
namespace {

std::string lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return s;
}

std::string joined(const std::vector<std::string>& v) {
  std::string s;
  for (const auto& x : v) s += (s.empty() ? "" : ", ") + x;
  return s;
}

Result<std::string> canonical(const std::string& name, const std::vector<std::string>& names,
                              const std::vector<std::pair<std::string, std::string>>& aliases, const char* kind) {
  const std::string l = lower(name);
  for (const auto& n : names) {
    if (lower(n) == l) return n;
  }
  for (const auto& [a, n] : aliases) {
    if (lower(a) == l) return n;
  }
  return makeError(ErrorCode::InvalidInput,
                   std::string("unknown ") + kind + " '" + name + "' (valid: " + joined(names) + ")");
}

bool needsNormals(const std::string& method) {
  return method != "Harris6D" && method != "SIFT3D" && method != "USC";
}

/// A copy with normals (settings.normals radius) when the method needs them.
Result<Cloud> withNormals(const Cloud& cloud, const FeatureSettings& s, bool need) {
  Cloud c = cloud;
  if (need && !c.hasNormals()) {
    if (Status st = estimateNormals(c, s.normals.radiusM); !st) return st;
  }
  return c;
}

}  // namespace

namespace features {
Status colourCheck(const std::string& method, const Cloud& cloud, const std::string& side) {
  if (methodNeedsColor(method) && !cloud.hasColor()) {
    return makeError(ErrorCode::Unsupported,
                     method + " needs colour (rgb) but the " + side + " cloud has no colour field");
  }
  return Status::ok();
}

}  // namespace features

namespace {
using features::colourCheck;

Result<Keypoints> detectImpl(const Cloud& c, const std::string& d, const FeatureSettings& s, int threads,
                             bool siftColor, bool plainPcl) {
  using features::HarrisMethod;
  if (d == "ISS") return features::detectIss(c, s.iss, threads);
  if (d == "Harris3D") return features::detectHarris3D(c, s.harris3d, HarrisMethod::Harris, threads);
  if (d == "Noble3D") return features::detectHarris3D(c, s.noble3d, HarrisMethod::Noble, threads);
  if (d == "Lowe3D") return features::detectHarris3D(c, s.lowe3d, HarrisMethod::Lowe, threads);
  if (d == "Tomasi3D") return features::detectHarris3D(c, s.tomasi3d, HarrisMethod::Tomasi, threads);
  if (d == "Curvature3D")
    return features::detectHarris3D(c, s.curvature3d, HarrisMethod::Curvature, threads, s.normals.radiusM);
  if (d == "Harris6D") return features::detectHarris6D(c, s.harris6d, threads, plainPcl);
  if (d == "SIFT3D") return features::detectSift(c, s.sift, siftColor, plainPcl);
  return features::detectSusan(c, s.susan, threads);
}

/// The radii at which detector `d` (canonical) asks a sorted tree on the whole cloud for the
/// neighbours of the cloud's own points: what SharedNeighbours can answer.
std::vector<double> sortedCloudRadii(const std::string& d, const FeatureSettings& s) {
  auto f = [](double r) { return static_cast<double>(static_cast<float>(r)); };
  if (d == "ISS") return {s.iss.salientRadiusM, s.iss.nonMaxRadiusM};
  if (d == "Harris3D") return {f(s.harris3d.radiusM)};
  if (d == "Noble3D") return {f(s.noble3d.radiusM)};
  if (d == "Lowe3D") return {f(s.lowe3d.radiusM)};
  if (d == "Tomasi3D") return {f(s.tomasi3d.radiusM)};
  if (d == "Curvature3D") return {f(s.curvature3d.radiusM), s.normals.radiusM};  // + PCA curvature
  if (d == "Harris6D") return {f(s.harris6d.radiusM)};
  if (d == "SUSAN3D") return {f(s.susan.radiusM)};
  return {};  // SIFT3D searches its downsampled octaves
}

}  // namespace

namespace features {
SharedNeighboursList shareDetectorNeighbours(const Cloud& cloud, const std::vector<std::string>& detectors,
                                             const FeatureSettings& s, bool normalsToo, const CancelToken& cancel) {
  // One list per point at the largest radius answers every smaller one (SharedNeighbours.hpp).
  std::size_t users = normalsToo ? 1 : 0;
  double largest = normalsToo ? s.normals.radiusM : 0.0;
  for (const auto& name : detectors) {
    const auto d = canonicalDetectorName(name);
    if (!d) continue;
    std::vector<double> radii = sortedCloudRadii(*d, s);
    users += radii.size();
    for (double r : radii) largest = std::max(largest, r);
  }
  if (users < 2) return {};
  // 16 M neighbours (128 MB) at most; a submap of the paper's holds about 2 M at 6 resolutions.
  constexpr std::size_t kMaxEntries = std::size_t(16) << 20;
  auto lists = buildSharedNeighbours(cloud, largest, kMaxEntries, cancel);
  if (!lists) return {};
  return {std::move(lists)};
}

Result<Keypoints> detectChecked(const Cloud& cloud, const std::string& name, const FeatureSettings& s,
                                ExecutionMode mode, bool siftColor, const std::string& side) {
  auto d = canonicalDetectorName(name);
  if (!d) return d.status();
  if (Status st = colourCheck(*d, cloud, side); !st) return st;
  if (*d == "SIFT3D" && siftColor && !cloud.hasColor()) {
    return makeError(ErrorCode::Unsupported, "SIFT3D on colour intensity needs colour (rgb) but the " + side +
                                                 " cloud has no colour field (use intensitySource 0 or 2)");
  }
  if (cloud.empty()) return makeError(ErrorCode::Empty, *d + ": the " + side + " cloud is empty");
  auto c = withNormals(cloud, s, needsNormals(*d));
  if (!c) return c.status();
  const int threads = mode == ExecutionMode::PclSingleThread ? 1 : features::resolveThreads(s.threads);
  return detectImpl(*c, *d, s, threads, siftColor, mode == ExecutionMode::PclSingleThread);
}

bool siftUsesColour(const FeatureSettings& s, bool coloured) {
  return s.sift.intensitySource == 1 || (s.sift.intensitySource == 0 && coloured);
}

}  // namespace features

using features::colourCheck;
using features::detectChecked;
using features::siftUsesColour;

const std::vector<std::string>& detectorNames() {
  static const std::vector<std::string> names{"ISS",         "Harris3D", "Noble3D", "Lowe3D", "Tomasi3D",
                                              "Curvature3D", "Harris6D", "SIFT3D",  "SUSAN3D"};
  return names;
}

const std::vector<std::string>& descriptorNames() {
  static const std::vector<std::string> names{"PFH", "PFHRGB", "SHOT", "CSHOT", "3DSC", "USC", "FPFH"};
  return names;
}

Result<std::string> canonicalDetectorName(const std::string& name) {
  return canonical(name, detectorNames(),
                   {{"Harris", "Harris3D"},
                    {"Noble", "Noble3D"},
                    {"Lowe", "Lowe3D"},
                    {"Tomasi", "Tomasi3D"},
                    {"Curvature", "Curvature3D"},
                    {"SIFT", "SIFT3D"},
                    {"SUSAN", "SUSAN3D"},
                    {"ISS3D", "ISS"}},
                   "detector");
}

Result<std::string> canonicalDescriptorName(const std::string& name) {
  return canonical(name, descriptorNames(), {{"SHOTColor", "CSHOT"}, {"ShapeContext3D", "3DSC"}}, "descriptor");
}

bool methodNeedsColor(const std::string& n) {
  return n == "Harris6D" || n == "PFHRGB" || n == "CSHOT";
}

int descriptorDimension(const std::string& n) {
  if (n == "PFH") return 125;
  if (n == "PFHRGB") return 250;
  if (n == "SHOT") return 352;
  if (n == "CSHOT") return 1344;
  if (n == "3DSC") return 1980;
  if (n == "USC") return 1960;
  if (n == "FPFH") return 33;
  return 0;
}

std::string toString(FeatureOutcome o) {
  switch (o) {
    case FeatureOutcome::Ok:
      return "ok";
    case FeatureOutcome::NoKeypoints:
      return "no keypoints";
    case FeatureOutcome::NoValidDescriptors:
      return "no valid descriptors";
    case FeatureOutcome::NoMatches:
      return "no matches";
  }
  return "?";
}

Result<Keypoints> detectKeypoints(const Cloud& cloud, const std::string& detector, const FeatureSettings& s,
                                  ExecutionMode mode) {
  features::PclQuiet quiet;
  return detectChecked(cloud, detector, s, mode, siftUsesColour(s, cloud.hasColor()), "input");
}

namespace {

/// computeDescriptors; with `alone` (PFHRGB, parallel) through describePfhRgbAlone.
Result<Descriptors> describeImpl(const Cloud& cloud, const std::vector<int>& keypoints, const std::string& name,
                                 const FeatureSettings& s, ExecutionMode mode, const CancelToken& cancel,
                                 features::PfhRgbCarries* alone,
                                 const std::vector<features::pfh::PfhRgbCarry>& carryIn) {
  features::PclQuiet quiet;
  auto d = canonicalDescriptorName(name);
  if (!d) return d.status();
  if (Status st = colourCheck(*d, cloud, "input"); !st) return st;
  for (int i : keypoints) {
    if (i < 0 || static_cast<std::size_t>(i) >= cloud.size()) {
      return makeError(ErrorCode::InvalidInput, *d + ": keypoint index " + std::to_string(i) + " is outside the cloud");
    }
  }
  Descriptors out;
  out.name = *d;
  out.dimension = descriptorDimension(*d);
  out.requested = keypoints.size();
  out.data.resize(0, out.dimension);
  if (keypoints.empty()) return out;
  auto c = withNormals(cloud, s, needsNormals(*d));
  if (!c) return c.status();
  const bool par = mode == ExecutionMode::Parallel;
  const int threads = par ? features::resolveThreads(s.threads) : 1;
  Result<features::RawDescriptors> raw = makeError(ErrorCode::Internal, "");
  if (alone) {
    if (*d != "PFHRGB" || !par) return makeError(ErrorCode::Internal, "describePfhRgbAlone: parallel PFHRGB only");
    raw = features::describePfhRgbAlone(*c, keypoints, s.pfhrgb, threads, cancel, *alone, carryIn);
  } else if (*d == "PFH")
    raw = features::describePfh(*c, keypoints, s.pfh, false, par, threads, cancel);
  else if (*d == "PFHRGB")
    raw = features::describePfh(*c, keypoints, s.pfhrgb, true, par, threads, cancel);
  else if (*d == "FPFH")
    raw = features::describeFpfh(*c, keypoints, s.fpfh, par, threads, cancel);
  else if (*d == "SHOT")
    raw = features::describeShot(*c, keypoints, s.shot, false, par, threads, cancel);
  else if (*d == "CSHOT")
    raw = features::describeShot(*c, keypoints, s.cshot, true, par, threads, cancel);
  else if (*d == "3DSC")
    raw = features::describe3dsc(*c, keypoints, s.sc3d, par, threads, cancel);
  else
    raw = features::describeUsc(*c, keypoints, s.usc, par, threads, cancel);
  if (!raw) return raw.status();
  const auto dim = static_cast<std::size_t>(raw->dimension);
  // SHOT/CSHOT/USC write NaN rows for an undefined reference frame, PFH/3DSC for an empty
  // neighbourhood. An all-zero SHOT row (no neighbours) carries no information either. On the
  // bits, so the loop vectorises: an exponent of all ones is inf or NaN.
  auto validRow = [dim](const float* row) {
    std::uint32_t nonFinite = 0, any = 0;
    for (std::size_t j = 0; j < dim; ++j) {
      std::uint32_t b;
      std::memcpy(&b, row + j, sizeof b);
      nonFinite |= static_cast<std::uint32_t>((b & 0x7f800000u) == 0x7f800000u);
      any |= b & 0x7fffffffu;
    }
    return nonFinite == 0 && any != 0;
  };
  auto& values = raw->values;
  Eigen::Index kept = 0;
  for (std::size_t k = 0; k < keypoints.size(); ++k) {
    if (!validRow(values.row(static_cast<Eigen::Index>(k)).data())) continue;
    if (kept != static_cast<Eigen::Index>(k)) values.row(kept) = values.row(static_cast<Eigen::Index>(k));
    out.keypointIndices.push_back(keypoints[k]);
    ++kept;
  }
  out.invalid = keypoints.size() - static_cast<std::size_t>(kept);
  if (kept != values.rows()) values.conservativeResize(kept, values.cols());  // in place: row-major rows
  out.data = std::move(values);
  return out;
}

}  // namespace

Result<Descriptors> computeDescriptors(const Cloud& cloud, const std::vector<int>& keypoints, const std::string& name,
                                       const FeatureSettings& s, ExecutionMode mode, const CancelToken& cancel) {
  return describeImpl(cloud, keypoints, name, s, mode, cancel, nullptr, {});
}

namespace features {
Result<Descriptors> computePfhRgbAlone(const Cloud& cloud, const std::vector<int>& keypoints, const FeatureSettings& s,
                                       const CancelToken& cancel, PfhRgbCarries& carries,
                                       const std::vector<pfh::PfhRgbCarry>& carryIn) {
  return describeImpl(cloud, keypoints, "PFHRGB", s, ExecutionMode::Parallel, cancel, &carries, carryIn);
}
}  // namespace features

}  // namespace loopscope::core
