// matchFeatures() and FeatureCache: normals once per submap, keypoints once per detector,
// descriptors and matching per pair. No PCL here.
#include "loopscope/core/features/FeatureCache.hpp"

#include <algorithm>
#include <chrono>

#include "cloud/CancelScope.hpp"
#include "cloud/SearchMeter.hpp"
#include "cloud/SharedNeighboursFwd.hpp"
#include "features/DetectorNeighbours.hpp"
#include "features/pcl/FeatureBackends.hpp"
#include "loopscope/core/cloud/CloudOps.hpp"

namespace loopscope::core {
namespace {
using Clock = std::chrono::steady_clock;
double msSince(Clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
}
const char* sideName(int k) {
  return k == 0 ? "source" : "target";
}
Status cancelled() {
  return makeError(ErrorCode::Cancelled, "feature matching cancelled");
}
/// A meter for one side's loop: `expected` searches take the step's fraction from..to.
std::shared_ptr<SearchMeter> meter(const ProgressFn& progress, std::string what, double expected, double from,
                                   double to) {
  if (!progress) return nullptr;
  reportProgress(progress, from, what);
  return std::make_shared<SearchMeter>(progress, std::move(what), expected, from, to);
}
/// `progress` on the part from..to of an outer one.
ProgressFn part(const ProgressFn& progress, double from, double to) {
  if (!progress) return {};
  return [progress, from, to](double f, const std::string& m) { progress(from + (to - from) * f, m); };
}
}  // namespace

FeatureCache::FeatureCache(const Cloud& source, const Cloud& target, FeatureSettings settings)
    : source_(source), target_(target), settings_(std::move(settings)) {}

// Normals once per cloud, shared by detector and descriptor. Non-finite points are dropped
// for PCL and indices mapped back to the submap as given.
Status FeatureCache::prepare(const CancelToken& cancel, const ProgressFn& progress) {
  if (prepared_) return Status::ok();
  CancelScope scope(cancel);
  const auto t = Clock::now();
  for (int k = 0; k < 2; ++k) {
    const Cloud& in = k == 0 ? source_ : target_;
    Side& side = sides_[k];
    side.toSubmap.clear();
    for (std::size_t i = 0; i < in.size(); ++i) {
      if (in.points[i].allFinite()) side.toSubmap.push_back(static_cast<int>(i));
    }
    side.cloud = side.toSubmap.size() == in.size() ? in : in.select(side.toSubmap);
    side.cloud.normals.clear();
    SearchMeterScope metered(
        meter(progress, std::string(sideName(k)) + " normals", double(side.cloud.size()), 0.5 * k, 0.5 * (k + 1)));
    if (!sharedDetectors_.empty()) {
      side.lists = features::shareDetectorNeighbours(side.cloud, sharedDetectors_, settings_, true, cancel);
    }
    const SharedNeighboursScope shared(side.lists);
    if (Status st = estimateNormals(side.cloud, settings_.normals.radiusM); !st) return st;
    if (cancel.cancelled()) return cancelled();
  }
  normalsMs_ = msSince(t);
  prepared_ = true;
  return Status::ok();
}

Result<FeatureCache::Detected*> FeatureCache::detect(const std::string& det, bool siftColor, const CancelToken& cancel,
                                                     const ProgressFn& progress) {
  const std::string key = det + (siftColor ? "/colour" : "/z");
  if (auto it = detected_.find(key); it != detected_.end()) {
    it->second.reused = true;
    return &it->second;
  }
  Detected d;
  const auto t = Clock::now();
  for (int k = 0; k < 2; ++k) {
    SearchMeterScope metered(meter(progress, std::string(sideName(k)) + " " + det + " keypoints",
                                   double(sides_[k].cloud.size()), 0.5 * k, 0.5 * (k + 1)));
    const SharedNeighboursScope shared(sides_[k].lists);
    auto res =
        features::detectChecked(sides_[k].cloud, det, settings_, ExecutionMode::Parallel, siftColor, sideName(k));
    if (cancel.cancelled()) return cancelled();  // what the drained loop found means nothing
    if (!res) return res.status();
    d.keypoints[k] = std::move(*res);
  }
  d.detectionMs = msSince(t);
  return &detected_.emplace(key, std::move(d)).first->second;
}

namespace {
/// totalMs: the pair's own cost, shared stages included as if computed for this pair.
void updateTotal(FeatureMatchResult& r) {
  const StageTimings& t = r.timings;
  r.timings.totalMs = t.normalsMs + t.detectionMs + t.descriptionMs + t.matchingMs;
}
}  // namespace

Result<FeatureMatchResult> FeatureCache::detect(const std::string& detector, const std::string& descriptor,
                                                const CancelToken& cancel, const ProgressFn& progress) {
  features::PclQuiet quiet;
  CancelScope scope(cancel);
  auto det = canonicalDetectorName(detector);
  if (!det) return det.status();
  auto desc = canonicalDescriptorName(descriptor);
  if (!desc) return desc.status();
  for (const auto& [cloud, side] : {std::pair<const Cloud*, const char*>{&source_, "source"}, {&target_, "target"}}) {
    if (countFinite(*cloud) == 0)
      return makeError(ErrorCode::Empty, std::string("the ") + side + " cloud has no valid points");
    if (Status st = features::colourCheck(*det, *cloud, side); !st) return st;
    if (Status st = features::colourCheck(*desc, *cloud, side); !st) return st;
  }
  const bool siftColor = features::siftUsesColour(settings_, source_.hasColor() && target_.hasColor());
  FeatureMatchResult r;
  r.detector = *det;
  r.descriptor = *desc;
  r.profile = toString(settings_.profile);
  r.resolutionM = settings_.resolutionM;

  const bool hadNormals = prepared_;
  // Normals take about as long as a detector: half of this step each (when not cached).
  const double normalsPart = hadNormals ? 0.0 : 0.5;
  if (Status st = prepare(cancel, part(progress, 0.0, normalsPart)); !st) return st;
  r.timings.normalsMs = normalsMs_;
  auto detected = detect(*det, siftColor, cancel, part(progress, normalsPart, 1.0));
  if (!detected) return detected.status();
  const Detected& d = **detected;
  r.timings.detectionMs = d.detectionMs;
  r.timings.normalsShared = hadNormals;
  r.timings.detectionShared = d.reused;
  r.source.points = source_.size();
  r.target.points = target_.size();
  // Keypoints reported in submap indices.
  auto mapBack = [&](int k, const Keypoints& in) {
    Keypoints out = in;
    for (auto& i : out.indices) i = sides_[k].toSubmap[static_cast<std::size_t>(i)];
    return out;
  };
  r.source.keypoints = mapBack(0, d.keypoints[0]);
  r.target.keypoints = mapBack(1, d.keypoints[1]);
  updateTotal(r);
  for (int k = 0; k < 2; ++k) {
    if (d.keypoints[k].size() == 0) {
      r.outcome = FeatureOutcome::NoKeypoints;
      r.message = *det + " found 0 keypoints on the " + sideName(k) + " cloud (profile " + r.profile +
                  "; try larger radii or 'scaled')";
      break;
    }
  }
  return r;
}

Result<std::array<Descriptors, 2>> FeatureCache::describe(FeatureMatchResult& r, const FeatureSettings& settings,
                                                          const CancelToken& cancel, const ProgressFn& progress) {
  features::PclQuiet quiet;
  CancelScope scope(cancel);
  const bool siftColor = features::siftUsesColour(settings_, source_.hasColor() && target_.hasColor());
  const auto it = detected_.find(r.detector + (siftColor ? "/colour" : "/z"));
  if (!prepared_ || it == detected_.end())
    return makeError(ErrorCode::InvalidInput, "describe: run detect for " + r.detector + " on this cache first");
  const Detected& d = it->second;
  std::array<Descriptors, 2> ds;
  const auto t = Clock::now();
  double reusedMs = 0.0;
  bool reused = false;
  for (int k = 0; k < 2; ++k) {
    SearchMeterScope metered(meter(progress, std::string(sideName(k)) + " " + r.descriptor + " descriptors",
                                   double(d.keypoints[k].size()), 0.5 * k, 0.5 * (k + 1)));
    auto res = describeSide(k, d.keypoints[k].indices, r.descriptor, settings, cancel, reusedMs, reused);
    if (cancel.cancelled()) return cancelled();
    if (!res) return res.status();
    ds[k] = std::move(*res);
    for (auto& i : ds[k].keypointIndices) i = sides_[k].toSubmap[static_cast<std::size_t>(i)];
    FeatureSide& side = k == 0 ? r.source : r.target;
    side.validDescriptors = ds[k].size();
    side.invalidDescriptors = ds[k].invalid;
  }
  r.timings.descriptionWorkMs = msSince(t);
  r.timings.descriptionMs = r.timings.descriptionWorkMs + reusedMs;
  r.timings.descriptionShared = reused;
  updateTotal(r);
  for (int k = 0; k < 2; ++k) {
    if (ds[k].size() == 0) {
      r.outcome = FeatureOutcome::NoValidDescriptors;
      r.message = r.descriptor + ": 0 valid descriptors on the " + sideName(k) + " cloud (" +
                  std::to_string(ds[k].invalid) + " of " + std::to_string(ds[k].requested) +
                  " keypoints had an empty neighbourhood or undefined reference frame)";
      break;
    }
  }
  return ds;
}

Result<Descriptors> FeatureCache::describeSide(int k, const std::vector<int>& keypoints, const std::string& descriptor,
                                               const FeatureSettings& settings, const CancelToken& cancel,
                                               double& reusedMs, bool& reused) {
  const Cloud& cloud = sides_[k].cloud;
  // Per-keypoint results independent of the other keypoints (FeatureCache.hpp says which).
  const bool rgb = descriptor == "PFHRGB";
  const bool keep = descriptor == "PFH" || descriptor == "FPFH" || descriptor == "SHOT" || descriptor == "CSHOT" ||
                    descriptor == "USC" || rgb;
  if (!keep) return computeDescriptors(cloud, keypoints, descriptor, settings, ExecutionMode::Parallel, cancel);
  DescriptorStore& store = described_[k][descriptor + "/" + settings.toJson()];
  std::vector<int> missing;
  for (int i : keypoints) {
    const auto it = store.byKeypoint.find(i);
    if (it == store.byKeypoint.end()) {
      missing.push_back(i);
    } else {
      reusedMs += it->second.shareMs;
      reused = true;
    }
  }
  const auto dim = static_cast<std::size_t>(descriptorDimension(descriptor));
  if (!missing.empty()) {
    const auto t = Clock::now();
    features::PfhRgbCarries carries;
    auto res = rgb ? features::computePfhRgbAlone(cloud, missing, settings, cancel, carries)
                   : computeDescriptors(cloud, missing, descriptor, settings, ExecutionMode::Parallel, cancel);
    if (!res) return res.status();
    const double share = msSince(t) / static_cast<double>(missing.size());
    for (std::size_t m = 0; m < missing.size(); ++m) {
      DescriptorStore::Entry e{-1, share};
      if (rgb) {
        e.readsCarry = carries.uses[m].readCarry;
        e.setsCarry = carries.uses[m].setCarry;
        e.leftCarry = {carries.left[m].f5, carries.left[m].f6, carries.left[m].f7};
      }
      store.byKeypoint[missing[m]] = e;
    }
    for (std::size_t row = 0; row < res->size(); ++row) {
      store.byKeypoint[res->keypointIndices[row]].row = static_cast<int>(store.values.size() / dim);
      const float* v = res->data.row(static_cast<Eigen::Index>(row)).data();
      store.values.insert(store.values.end(), v, v + dim);
    }
  }
  // PFHRGB: the positions in this list that one computation over it describes from carried
  // ratios, described again from those: by position, since a list may name a keypoint twice.
  constexpr int kKept = -2;                                   // the stored row stands
  std::vector<int> again(rgb ? keypoints.size() : 0, kKept);  // else a row of `redone`, -1: invalid
  Descriptors redone;
  if (rgb) {
    features::PfhRgbCarries listed;
    for (int i : keypoints) {
      const auto& e = store.byKeypoint.at(i);
      listed.uses.push_back({e.readsCarry, e.setsCarry});
      listed.left.push_back({e.leftCarry[0], e.leftCarry[1], e.leftCarry[2]});
    }
    std::vector<std::size_t> at;
    std::vector<int> redo;
    std::vector<features::pfh::PfhRgbCarry> from;
    for (const auto& [position, carry] : features::pfh::carriedInto(listed.uses, listed.left)) {
      at.push_back(position);
      redo.push_back(keypoints[position]);
      from.push_back(carry);
    }
    if (!redo.empty()) {
      features::PfhRgbCarries ignored;
      auto res = features::computePfhRgbAlone(cloud, redo, settings, cancel, ignored, from);
      if (!res) return res.status();
      redone = std::move(*res);
      // Valid rows come in list order. (A keypoint that reads carried ratios has a pair, so its
      // row is valid whichever ratios it starts from; the walk does not rely on that.)
      std::size_t next = 0;
      for (std::size_t r = 0; r < redo.size(); ++r) {
        const bool valid = next < redone.size() && redone.keypointIndices[next] == redo[r];
        again[at[r]] = valid ? static_cast<int>(next++) : -1;
      }
    }
  }
  // Assembled as computeDescriptors returns them: valid rows in keypoint order, the rest counted.
  Descriptors out;
  out.name = descriptor;
  out.dimension = static_cast<int>(dim);
  out.requested = keypoints.size();
  std::vector<const float*> rows;
  for (std::size_t p = 0; p < keypoints.size(); ++p) {
    const int i = keypoints[p];
    const bool isRedone = rgb && again[p] != kKept;
    const int row = isRedone ? again[p] : store.byKeypoint.at(i).row;
    if (row >= 0) {
      out.keypointIndices.push_back(i);
      rows.push_back(isRedone ? redone.data.row(row).data()
                              : store.values.data() + static_cast<std::size_t>(row) * dim);
    } else {
      ++out.invalid;
    }
  }
  out.data.resize(static_cast<Eigen::Index>(rows.size()), static_cast<Eigen::Index>(dim));
  for (std::size_t r = 0; r < rows.size(); ++r)
    std::copy_n(rows[r], dim, out.data.row(static_cast<Eigen::Index>(r)).data());
  return out;
}

Result<Descriptors> FeatureCache::describeKeypoints(int side, const std::vector<int>& keypoints,
                                                    const std::string& descriptor, const CancelToken& cancel) {
  features::PclQuiet quiet;
  CancelScope scope(cancel);
  auto d = canonicalDescriptorName(descriptor);
  if (!d) return d.status();
  if (side != 0 && side != 1) return makeError(ErrorCode::InvalidInput, "describeKeypoints: side is 0 or 1");
  if (Status st = features::colourCheck(*d, side == 0 ? source_ : target_, sideName(side)); !st) return st;
  if (Status st = prepare(cancel, {}); !st) return st;
  const Side& s = sides_[side];
  std::vector<int> local;  // cloud indices
  local.reserve(keypoints.size());
  for (int i : keypoints) {
    const auto it = std::lower_bound(s.toSubmap.begin(), s.toSubmap.end(), i);
    if (it == s.toSubmap.end() || *it != i) {
      return makeError(ErrorCode::InvalidInput, *d + ": keypoint " + std::to_string(i) +
                                                    " is not a finite point of the " + sideName(side) + " cloud");
    }
    local.push_back(static_cast<int>(it - s.toSubmap.begin()));
  }
  double reusedMs = 0.0;
  bool reused = false;
  auto res = describeSide(side, local, *d, settings_, cancel, reusedMs, reused);
  if (!res) return res;
  for (auto& i : res->keypointIndices) i = s.toSubmap[static_cast<std::size_t>(i)];
  return res;
}

void FeatureCache::matchDescribed(FeatureMatchResult& r, const std::array<Descriptors, 2>& ds,
                                  const MatchSettings& settings) {
  const auto t = Clock::now();
  r.correspondences = matchDescriptors(ds[0], ds[1], settings);
  r.timings.matchingMs = msSince(t);
  updateTotal(r);
  if (r.correspondences.empty()) {
    r.outcome = FeatureOutcome::NoMatches;
    r.message = "no descriptor matches survived";
  }
}

Result<FeatureMatchResult> FeatureCache::match(const std::string& detector, const std::string& descriptor,
                                               const ProgressFn& progress, const CancelToken& cancel) {
  auto r = detect(detector, descriptor, cancel, part(progress, 0.0, 0.6));
  if (!r || !r->ok()) return r;
  reportProgress(progress, 0.6, "keypoints detected");
  auto ds = describe(*r, settings_, cancel, part(progress, 0.6, 0.95));
  if (!ds) return ds.status();
  if (!r->ok()) return r;
  reportProgress(progress, 0.95, "descriptors computed; matching");
  matchDescribed(*r, *ds, settings_.matching);
  reportProgress(progress, 1.0, "matching done");
  return r;
}

Result<FeatureMatchResult> matchFeatures(const Cloud& source, const Cloud& target, const std::string& detector,
                                         const std::string& descriptor, const FeatureSettings& s,
                                         const ProgressFn& progress, const CancelToken& cancel) {
  FeatureCache cache(source, target, s);
  return cache.match(detector, descriptor, progress, cancel);
}

}  // namespace loopscope::core
