#include <gtest/gtest.h>

#include <Eigen/SVD>
#include <algorithm>
#include <cmath>
#include <random>

#include "loopscope/core/alignment/teaser/AdaptiveVoting.hpp"
#include "loopscope/core/alignment/teaser/GncTls.hpp"
#include "loopscope/core/geometry/Kabsch.hpp"
#include "loopscope/core/geometry/Se3.hpp"
#include "support/SyntheticAlignment.hpp"

using namespace loopscope::core;
using loopscope::test::randomInBall;
using loopscope::test::randomPose;

TEST(GncTls, MatchesTheClosedFormRotationWithoutOutliers) {
  for (unsigned seed : {1u, 2u, 3u}) {
    std::mt19937 rng(seed);
    const Eigen::Matrix3d R = randomPose(rng).linear();
    std::vector<Eigen::Vector3d> a, b;
    for (int i = 0; i < 200; ++i) {
      a.push_back(randomInBall(rng, 5.0));
      b.push_back(R * a.back() + randomInBall(rng, 0.05));
    }
    GncTlsSettings s;
    s.noiseBoundM = 0.1;
    const GncTlsResult r = solveRotationGncTls(a, b, s);
    ASSERT_TRUE(r.valid) << r.reason;
    const Eigen::Matrix3d closedForm = weightedRotation(a, b);
    EXPECT_LT(rotationAngleDeg(r.R, closedForm), 1e-9);
    EXPECT_EQ(r.inliers.size(), a.size());
    EXPECT_LT(rotationAngleDeg(r.R, R), 0.2);
  }
}

TEST(GncTls, RejectsSeventyPercentOutliersAndKeepsTheInliers) {
  for (unsigned seed : {4u, 5u, 6u}) {
    std::mt19937 rng(seed);
    const Eigen::Matrix3d R = randomPose(rng).linear();
    std::vector<Eigen::Vector3d> a, b;
    std::vector<bool> truth;
    for (int i = 0; i < 300; ++i) {
      a.push_back(randomInBall(rng, 5.0));
      const bool inlier = i % 10 < 3;
      b.push_back(inlier ? Eigen::Vector3d(R * a.back() + randomInBall(rng, 0.05)) : randomInBall(rng, 5.0));
      truth.push_back(inlier);
    }
    GncTlsSettings s;
    s.noiseBoundM = 0.1;
    const GncTlsResult r = solveRotationGncTls(a, b, s);
    ASSERT_TRUE(r.valid) << r.reason;
    EXPECT_LT(rotationAngleDeg(r.R, R), 0.5) << "seed " << seed;
    std::size_t correct = 0;
    for (int i : r.inliers) correct += truth[static_cast<std::size_t>(i)] ? 1 : 0;
    EXPECT_GE(correct, 85u);
    EXPECT_LE(r.inliers.size() - correct, 5u);
  }
}

TEST(GncTls, ParallelMeasurementsAreReportedUnobservable) {
  std::vector<Eigen::Vector3d> a, b;
  for (int i = 1; i <= 10; ++i) {
    a.emplace_back(i, 0, 0);
    b.emplace_back(0, i, 0);
  }
  const GncTlsResult r = solveRotationGncTls(a, b);
  EXPECT_FALSE(r.valid);
  EXPECT_NE(r.reason.find("unobservable"), std::string::npos) << r.reason;
}

TEST(AdaptiveVoting, FindsTheConsensusValueAmongUniformOutliers) {
  std::mt19937 rng(9);
  std::uniform_real_distribution<double> out(-10.0, 10.0), in(-0.01, 0.01);
  std::vector<double> v;
  for (int i = 0; i < 20; ++i) v.push_back(1.0 + in(rng));
  for (int i = 0; i < 60; ++i) v.push_back(out(rng));
  const VotingResult r = adaptiveVotingTls(v, 0.02);
  EXPECT_NEAR(r.estimate, 1.0, 0.01);
  std::size_t trueInliers = 0;
  for (int i : r.inliers) trueInliers += i < 20 ? 1 : 0;
  EXPECT_EQ(trueInliers, 20u);
}

TEST(AdaptiveVoting, EqualsTheEndpointSweepOverMaximalConsensusSetsWithTiesAndClusters) {
  // Reference: the textbook sweep over all 2n sorted endpoints (enters first at equal
  // positions), each maximal consensus set (right after an enter) scored from scratch.
  auto reference = [](const std::vector<double>& v, double c) {
    std::vector<std::pair<double, int>> ev;
    for (std::size_t i = 0; i < v.size(); ++i) {
      ev.emplace_back(v[i] - c, static_cast<int>(i) + 1);
      ev.emplace_back(v[i] + c, -(static_cast<int>(i) + 1));
    }
    std::sort(ev.begin(), ev.end(), [](const auto& x, const auto& y) {
      return x.first != y.first ? x.first < y.first : x.second > y.second;
    });
    std::vector<bool> in(v.size(), false);
    double bestCost = 1e300, best = 0.0;
    for (const auto& [pos, id] : ev) {
      (void)pos;
      in[static_cast<std::size_t>(std::abs(id) - 1)] = id > 0;
      if (id < 0) continue;
      double sum = 0.0, k = 0.0;
      for (std::size_t i = 0; i < v.size(); ++i) {
        if (in[i]) {
          sum += v[i];
          k += 1.0;
        }
      }
      const double mean = sum / k;
      double cost = static_cast<double>(v.size()) - k;
      for (std::size_t i = 0; i < v.size(); ++i) {
        if (in[i]) cost += (v[i] - mean) * (v[i] - mean) / (c * c);
      }
      if (cost < bestCost - 1e-12) {
        bestCost = cost;
        best = mean;
      }
    }
    return best;
  };
  for (unsigned seed = 1; seed <= 60; ++seed) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    std::vector<double> v;
    const int n = 1 + static_cast<int>(seed % 23);
    for (int i = 0; i < n; ++i) {
      // Clusters and exact repeats, so equal endpoints occur.
      const double x = seed % 3 == 0 ? std::round(u(rng) * 4.0) / 8.0 : u(rng);
      v.push_back(x + 40.0);  // away from 0, as translations are
      if (i % 4 == 0) v.push_back(x + 40.0);
    }
    const double c = 0.05 + 0.1 * (seed % 4);
    const VotingResult r = adaptiveVotingTls(v, c);
    EXPECT_NEAR(r.estimate, reference(v, c), 1e-9) << "seed " << seed;
    double cost = 0.0;
    for (double vi : v) cost += std::min((r.estimate - vi) * (r.estimate - vi) / (c * c), 1.0);
    EXPECT_NEAR(r.cost, cost, 1e-9);
    for (int i : r.inliers) {
      EXPECT_LE(std::abs(v[static_cast<std::size_t>(i)] - r.estimate), c);
    }
  }
}

TEST(GncTls, AllPairsClosedFormEqualsGncOnEveryPairAndRefusesAPairThatDoesNotFit) {
  for (unsigned seed : {11u, 12u, 13u}) {
    std::mt19937 rng(seed);
    const Eigen::Isometry3d T = randomPose(rng);
    std::vector<Eigen::Vector3d> src, tgt;
    for (int i = 0; i < 40; ++i) {
      src.push_back(randomInBall(rng, 5.0));
      tgt.push_back(T * src.back() + randomInBall(rng, 0.01));
    }
    std::vector<Eigen::Vector3d> a, b;
    for (std::size_t i = 0; i < src.size(); ++i) {
      for (std::size_t j = i + 1; j < src.size(); ++j) {
        a.push_back(src[j] - src[i]);
        b.push_back(tgt[j] - tgt[i]);
      }
    }
    GncTlsSettings s;
    s.noiseBoundM = 0.1;
    const GncTlsResult gnc = solveRotationGncTls(a, b, s);
    ASSERT_TRUE(gnc.valid) << gnc.reason;
    ASSERT_EQ(gnc.iterations, 1);
    ASSERT_EQ(gnc.inliers.size(), a.size());
    Eigen::Isometry3d fit;
    ASSERT_TRUE(allPairsRotationFits(src, tgt, s.noiseBoundM, fit));
    EXPECT_LT(rotationAngleDeg(fit.linear(), gnc.R), 1e-9) << "seed " << seed;
    EXPECT_EQ(fit.matrix(), weightedRigidFit(src, tgt).matrix()) << "seed " << seed;

    // One point moved by 0.3 m: its pairs no longer fit a 0.1 m bound, and GNC no longer stops
    // at its first iteration either.
    tgt[7] += Eigen::Vector3d(0.3, 0.0, 0.0);
    for (std::size_t i = 0, m = 0; i < src.size(); ++i) {
      for (std::size_t j = i + 1; j < src.size(); ++j, ++m) b[m] = tgt[j] - tgt[i];
    }
    Eigen::Isometry3d untouched;
    untouched.matrix().setZero();
    EXPECT_FALSE(allPairsRotationFits(src, tgt, s.noiseBoundM, untouched));
    EXPECT_TRUE(untouched.matrix().isZero());
    EXPECT_GT(solveRotationGncTls(a, b, s).iterations, 1);
  }
}

TEST(Kabsch, SpreadRatioMatchesTheSingularValuesAndFlagsCollinearPoints) {
  std::mt19937 rng(5);
  for (double squash : {1.0, 0.3, 1e-2, 1e-4, 1e-6, 0.0}) {
    std::vector<Eigen::Vector3d> p;
    for (int i = 0; i < 30; ++i) {
      const Eigen::Vector3d q = randomInBall(rng, 3.0);
      p.emplace_back(q.x() + 100.0, squash * q.y() - 50.0, squash * q.z());  // far from the origin
    }
    Eigen::MatrixXd M(3, static_cast<Eigen::Index>(p.size()));
    Eigen::Vector3d c = Eigen::Vector3d::Zero();
    for (const auto& q : p) c += q;
    c /= static_cast<double>(p.size());
    for (std::size_t i = 0; i < p.size(); ++i) M.col(static_cast<Eigen::Index>(i)) = p[i] - c;
    const Eigen::Vector3d sv = Eigen::JacobiSVD<Eigen::MatrixXd>(M).singularValues();
    const double expected = sv(1) / sv(0);
    EXPECT_NEAR(spreadRank2Ratio(p), expected, 1e-12 + 1e-9 * expected) << "squash " << squash;
    if (squash == 0.0) {
      EXPECT_LT(spreadRank2Ratio(p), 1e-7);
    }
    // The shortcut decides as the ratio does, on either side of the threshold.
    for (double thr : {1e-6, 1e-4, 1e-3, 1e-2, 0.1, 0.3, 0.9}) {
      EXPECT_EQ(spreadRank2AtLeast(p, thr), spreadRank2Ratio(p) >= thr) << "squash " << squash << " thr " << thr;
    }
  }
}

TEST(Kabsch, RecoversARigidTransformExactly) {
  std::mt19937 rng(3);
  const Eigen::Isometry3d T = randomPose(rng);
  std::vector<Eigen::Vector3d> s, t;
  for (int i = 0; i < 10; ++i) {
    s.push_back(randomInBall(rng, 2.0));
    t.push_back(T * s.back());
  }
  const PoseError e = poseError(weightedRigidFit(s, t), T);
  EXPECT_LT(e.rotationDeg, 1e-9);
  EXPECT_LT(e.translationM, 1e-9);
}
