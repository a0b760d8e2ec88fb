#include "loopscope/core/alignment/CoarseAligner.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <utility>

#include "alignment/pcl/RansacCoarse.hpp"
#include "loopscope/core/alignment/teaser/AdaptiveVoting.hpp"
#include "loopscope/core/alignment/teaser/CompatibilityGraph.hpp"
#include "loopscope/core/alignment/teaser/GncTls.hpp"
#include "loopscope/core/alignment/teaser/MaxClique.hpp"
#include "loopscope/core/geometry/Kabsch.hpp"

namespace loopscope::core {
namespace {

using Clock = std::chrono::steady_clock;

class StageTimer {
 public:
  explicit StageTimer(Clock::time_point start) : last_(start) {}
  double lap() {
    const auto now = Clock::now();
    const double ms = std::chrono::duration<double, std::milli>(now - last_).count();
    last_ = now;
    return ms;
  }
  /// The time of the last lap (one clock reading fewer for the total).
  Clock::time_point last() const { return last_; }

 private:
  Clock::time_point last_;
};

/// Below this ratio of the second to the first principal spread the points are treated as
/// collinear: the rotation about their line is unobservable.
constexpr double kCollinearRatio = 1e-3;
/// 20000^2 pair tests take seconds; beyond that the graph is neither fast nor small.
constexpr std::size_t kMaxGraphVertices = 20000;
/// Up to this many vertices (4 words a row) the graph and the clique search use a bit matrix.
constexpr std::size_t kDenseGraphVertices = 256;

std::vector<int> mapIndices(const std::vector<int>& local, const std::vector<int>& used) {
  std::vector<int> out;
  out.reserve(local.size());
  for (int i : local) out.push_back(used[static_cast<std::size_t>(i)]);
  // `used` ascends, so sorted local indices map to sorted ones.
  if (!std::is_sorted(local.begin(), local.end())) std::sort(out.begin(), out.end());
  return out;
}

void gather(const std::vector<Eigen::Vector3d>& p, const std::vector<int>& idx, std::vector<Eigen::Vector3d>& out) {
  out.clear();
  out.reserve(idx.size());
  for (int i : idx) out.push_back(p[static_cast<std::size_t>(i)]);
}

std::vector<Eigen::Vector3d> gather(const std::vector<Eigen::Vector3d>& p, const std::vector<int>& idx) {
  std::vector<Eigen::Vector3d> out;
  gather(p, idx, out);
  return out;
}

/// TIM pairs over the clique (positions into `members`): all pairs if they fit the cap, else
/// pairs at strides 1, 2, ... so every member appears in up to 2 * strides measurements.
void timPairs(std::size_t k, std::size_t cap, std::vector<std::pair<int, int>>& pairs) {
  pairs.clear();
  const int n = static_cast<int>(k);
  pairs.reserve(std::min(k * (k - 1) / 2, cap));
  if (k * (k - 1) / 2 <= cap) {
    for (int i = 0; i < n; ++i)
      for (int j = i + 1; j < n; ++j) pairs.emplace_back(i, j);
    return;
  }
  for (int stride = 1; stride < n && pairs.size() < cap; ++stride) {
    for (int i = 0; i + stride < n && pairs.size() < cap; ++i) pairs.emplace_back(i, i + stride);
  }
}

/// Sets the final inliers, the "feature matching failed" flag and the closing trace entry.
void finish(CoarseResult& r, const Correspondences& c, const CoarseSettings& s, const std::vector<int>& candidates,
            StageTimer& timer, Clock::time_point t0) {
  r.finalInliers.clear();
  r.finalInliers.reserve(candidates.size());
  for (int i : candidates) {
    const auto k = static_cast<std::size_t>(i);
    if ((c.tgt[k] - r.T_target_source * c.src[k]).norm() <= 2.0 * s.noiseBoundM) {
      r.finalInliers.push_back(i);
    }
  }
  const std::size_t minInliers = std::max<std::size_t>(3, s.minInliers);
  if (r.finalInliers.size() < minInliers) {
    r.valid = false;
    r.reason = "feature matching failed: " + std::to_string(r.finalInliers.size()) +
               " final inliers, fewer than the minimum " + std::to_string(minInliers);
  } else {
    r.valid = true;
    r.reason.clear();
  }
  r.matchingFailed = !r.valid;
  r.stages.push_back({"final", r.finalInliers.size(), timer.lap(), r.valid ? "valid" : r.reason});
  r.totalMs = std::chrono::duration<double, std::milli>(timer.last() - t0).count();
}

CoarseResult invalid(CoarseResult r, std::string reason, Clock::time_point t0) {
  r.valid = false;
  r.matchingFailed = true;
  r.reason = std::move(reason);
  r.T_target_source = Eigen::Isometry3d::Identity();
  r.totalMs = std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
  return r;
}

}  // namespace

double modifiedRecall(std::size_t inliers, std::size_t features) {
  return features == 0 ? 0.0 : static_cast<double>(inliers) / static_cast<double>(features);
}

CoarseResult alignCoarse(const Correspondences& c, const CoarseSettings& s, const CancelToken& cancel,
                         const ProgressFn& progress) {
  const auto t0 = Clock::now();
  StageTimer timer(t0);
  CoarseResult r;
  r.stages.reserve(6);
  if (!(s.noiseBoundM > 0.0) || !std::isfinite(s.noiseBoundM)) {
    return invalid(r, "noise bound must be a positive number of metres, got " + std::to_string(s.noiseBoundM), t0);
  }
  if (const std::string err = validateCorrespondences(c); !err.empty()) return invalid(r, err, t0);
  if (c.size() < 3) {
    return invalid(r, "coarse alignment needs at least 3 correspondences, got " + std::to_string(c.size()), t0);
  }

  // Stage 0: best-N cap by descriptor distance.
  r.used = bestCorrespondences(c, s.maxCorrespondences);
  r.capped = r.used.size() < c.size();
  r.droppedByCap = c.size() - r.used.size();
  r.stages.push_back({"cap", r.used.size(), timer.lap(),
                      r.capped ? "dropped " + std::to_string(r.droppedByCap) +
                                     (c.descriptorDistance.empty() ? " (no descriptor distances: kept the first)"
                                                                   : " by descriptor distance")
                               : "no cap"});
  if (r.used.size() > kMaxGraphVertices) {
    return invalid(r,
                   std::to_string(r.used.size()) +
                       " correspondences after capping: the O(N^2) "
                       "compatibility graph allows at most " +
                       std::to_string(kMaxGraphVertices) + " (lower maxCorrespondences)",
                   t0);
  }
  // Without a cap `used` is every index: the caller's points as they are.
  std::vector<Eigen::Vector3d> srcUsed, tgtUsed;
  if (r.capped) {
    srcUsed = gather(c.src, r.used);
    tgtUsed = gather(c.tgt, r.used);
  }
  const std::vector<Eigen::Vector3d>& src = r.capped ? srcUsed : c.src;
  const std::vector<Eigen::Vector3d>& tgt = r.capped ? tgtUsed : c.tgt;
  if (!spreadRank2AtLeast(src, kCollinearRatio) || !spreadRank2AtLeast(tgt, kCollinearRatio)) {
    return invalid(r, "rotation unobservable: the correspondences are collinear or coincident", t0);
  }

  if (s.method == CoarseMethod::Ransac) {
    reportProgress(progress, 0.1, "RANSAC over correspondences");
    const double thr = s.ransacInlierThresholdM > 0.0 ? s.ransacInlierThresholdM : s.noiseBoundM;
    const auto out = detail::ransacCorrespondences(src, tgt, thr, s.ransacMaxIterations);
    if (!out.error.empty()) return invalid(r, out.error, t0);
    r.T_target_source = out.T_target_source;
    std::vector<int> inl = out.inliers;
    if (s.refineOnInliers && inl.size() >= 3 && spreadRank2AtLeast(gather(src, inl), kCollinearRatio)) {
      r.T_target_source = weightedRigidFit(gather(src, inl), gather(tgt, inl));
    }
    r.translationInliers = mapIndices(inl, r.used);
    r.stages.push_back({"ransac", inl.size(), timer.lap(), "PCL CorrespondenceRejectorSampleConsensus"});
    finish(r, c, s, r.translationInliers, timer, t0);
    return r;
  }

  // Stage 1: compatibility graph of pairwise invariants (TEASER Sec. V).
  reportProgress(progress, 0.05, "building the compatibility graph");
  MaxCliqueSettings mcs;
  mcs.timeBudgetMs = s.cliqueTimeBudgetMs;
  MaxCliqueResult clique;
  // Stage 2 starts when the graph is built (either form); false when cancelled meanwhile.
  const auto graphBuilt = [&](std::size_t vertices, std::size_t edges) {
    r.graphVertices = vertices;
    r.graphEdges = edges;
    r.stages.push_back({"graph", vertices, timer.lap(), "edges " + std::to_string(edges)});
    reportProgress(progress, 0.3, "maximum clique");
    return !cancel.cancelled();
  };
  if (src.size() <= kDenseGraphVertices) {
    // Small problems: a bit matrix, no adjacency lists (at 100 correspondences building the
    // lists took as long as the pair tests). Same edges, same clique.
    thread_local DenseGraph dense;
    const std::size_t edges = buildCompatibilityGraph(src, tgt, s.noiseBoundM, dense);
    if (!graphBuilt(dense.vertexCount(), edges)) return invalid(r, "cancelled", t0);
    clique = findMaxClique(dense, mcs, cancel);
  } else {
    // Kept per thread between calls (rows keep their memory); a huge one is released on return.
    thread_local Graph graph;
    buildCompatibilityGraph(src, tgt, s.noiseBoundM, graph);
    const struct ReleaseHuge {
      Graph& g;
      ~ReleaseHuge() {
        if (g.edgeCount() > (std::size_t(8) << 20)) g = Graph{};
      }
    } releaseHuge{graph};
    if (!graphBuilt(graph.vertexCount(), graph.edgeCount())) return invalid(r, "cancelled", t0);
    clique = findMaxClique(graph, mcs, cancel);
  }
  if (cancel.cancelled()) return invalid(r, "cancelled", t0);
  r.cliqueExact = clique.exact;
  r.cliqueMembers = mapIndices(clique.members, r.used);
  r.stages.push_back({"clique", clique.members.size(), timer.lap(),
                      clique.exact ? "exact" : (clique.timedOut ? "heuristic (time budget)" : "heuristic")});
  if (clique.members.size() < 3) {
    return invalid(r,
                   "feature matching failed: the largest consistent set has " + std::to_string(clique.members.size()) +
                       " correspondences (need >= 3)",
                   t0);
  }
  // Kept per thread between calls, as the other buffers here.
  thread_local std::vector<Eigen::Vector3d> cs, ct;
  gather(src, clique.members, cs);
  gather(tgt, clique.members, ct);
  if (!spreadRank2AtLeast(cs, kCollinearRatio)) {
    return invalid(r, "rotation unobservable: the consistent correspondences are collinear", t0);
  }

  // Stage 3: rotation by GNC-TLS on TIMs; their noise bound is 2 beta (TEASER Eq. 10).
  reportProgress(progress, 0.6, "rotation (GNC-TLS)");
  const std::size_t members = clique.members.size();
  const std::size_t timCap = std::max<std::size_t>(s.maxRotationTims, 3);
  std::vector<int> rotLocal;  // indices into src/tgt
  Eigen::Matrix3d rotR;
  std::string rotNote;
  // The closed form's least-squares fit of the whole clique: also the refit below when the
  // translation keeps every member (the same points, so the same fit; one SVD saved).
  Eigen::Isometry3d cliqueFit;
  bool haveCliqueFit = false;
  if (members * (members - 1) / 2 <= timCap && allPairsRotationFits(cs, ct, 2.0 * s.noiseBoundM, cliqueFit)) {
    haveCliqueFit = true;
    rotR = cliqueFit.linear();
    // The common case: GNC-TLS on all pairs would stop at its first, least-squares iteration
    // with every TIM kept; that answer in O(members) (the clique's spread was checked above,
    // so the rotation is observable).
    r.rotationIterations = 1;
    rotLocal = clique.members;
    const std::string all = std::to_string(members * (members - 1) / 2);
    rotNote.reserve(2 * all.size() + 40);  // one allocation, not one per piece
    rotNote.append(all).append("/").append(all).append(" TIMs, 1 GNC iterations (closed form)");
  } else {
    // Kept per thread between calls, as the graph: 20000 TIMs are buffers of 160 to 480 kB.
    // Measured at 1000 correspondences (50 % outliers): the rotation stage took 1.6 ms with them
    // allocated per call (the profile: kernel, malloc, memset), 0.24 ms kept.
    thread_local std::vector<std::pair<int, int>> pairs;
    timPairs(members, timCap, pairs);
    thread_local std::vector<Eigen::Vector3d> a, b;
    a.clear();
    b.clear();
    for (const auto& [i, j] : pairs) {
      a.push_back(cs[static_cast<std::size_t>(j)] - cs[static_cast<std::size_t>(i)]);
      b.push_back(ct[static_cast<std::size_t>(j)] - ct[static_cast<std::size_t>(i)]);
    }
    GncTlsSettings gs;
    gs.noiseBoundM = 2.0 * s.noiseBoundM;
    gs.gncFactor = s.gncFactor;
    gs.maxIterations = s.gncMaxIterations;
    gs.costThreshold = s.gncCostThreshold;
    thread_local GncTlsResult rot;
    solveRotationGncTls(a, b, gs, rot);
    r.rotationIterations = rot.iterations;
    if (!rot.valid) return invalid(r, rot.reason, t0);
    // A member is a rotation inlier when most of its TIMs survived GNC.
    std::vector<int> kept(clique.members.size(), 0), total(clique.members.size(), 0);
    for (std::size_t m = 0; m < pairs.size(); ++m) {
      const bool in = rot.weights[m] > 0.5;
      for (int e : {pairs[m].first, pairs[m].second}) {
        ++total[static_cast<std::size_t>(e)];
        kept[static_cast<std::size_t>(e)] += in ? 1 : 0;
      }
    }
    for (std::size_t m = 0; m < clique.members.size(); ++m) {
      if (kept[m] > 0 && 2 * kept[m] >= total[m]) rotLocal.push_back(clique.members[m]);
    }
    rotR = rot.R;
    rotNote = std::to_string(rot.inliers.size()) + "/" + std::to_string(pairs.size()) + " TIMs, " +
              std::to_string(rot.iterations) + " GNC iterations";
  }
  r.rotationInliers = mapIndices(rotLocal, r.used);
  r.stages.push_back({"rotation", rotLocal.size(), timer.lap(), std::move(rotNote)});

  // Stage 4: translation by component-wise adaptive voting (TEASER Alg. 2), bound beta.
  reportProgress(progress, 0.8, "translation (adaptive voting)");
  Eigen::Vector3d t = Eigen::Vector3d::Zero();
  thread_local std::vector<int> votes;
  votes.assign(rotLocal.size(), 0);
  thread_local std::vector<Eigen::Vector3d> residual;  // t_k - R s_k, one product per member
  thread_local std::vector<double> values;
  residual.clear();
  for (int i : rotLocal) {
    const auto k = static_cast<std::size_t>(i);
    residual.push_back(tgt[k] - rotR * src[k]);
  }
  thread_local VotingResult v;
  for (int axis = 0; axis < 3; ++axis) {
    values.clear();
    for (const auto& d : residual) values.push_back(d(axis));
    adaptiveVotingTls(values, s.noiseBoundM, v);
    t(axis) = v.estimate;
    for (int i : v.inliers) ++votes[static_cast<std::size_t>(i)];
  }
  std::vector<int> transLocal;
  transLocal.reserve(rotLocal.size());
  for (std::size_t m = 0; m < rotLocal.size(); ++m) {
    if (votes[m] == 3) transLocal.push_back(rotLocal[m]);
  }
  r.T_target_source.linear() = rotR;
  r.T_target_source.translation() = t;
  r.translationInliers = mapIndices(transLocal, r.used);
  r.stages.push_back({"translation", transLocal.size(), timer.lap(), "inliers on all 3 axes"});

  if (s.refineOnInliers && haveCliqueFit && transLocal == clique.members) {
    r.T_target_source = cliqueFit;  // its spread was checked above
  } else if (s.refineOnInliers && transLocal.size() >= 3 &&
             spreadRank2AtLeast(gather(src, transLocal), kCollinearRatio)) {
    r.T_target_source = weightedRigidFit(gather(src, transLocal), gather(tgt, transLocal));
  }
  reportProgress(progress, 1.0, "coarse alignment done");
  finish(r, c, s, r.translationInliers, timer, t0);
  return r;
}

}  // namespace loopscope::core
