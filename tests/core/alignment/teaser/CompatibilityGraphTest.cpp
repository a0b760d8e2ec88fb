// The single-precision pair loop of buildCompatibilityGraph gives exactly the graph of the
// plain double-precision test, also for pairs on the bound and far from the origin.
#include <gtest/gtest.h>

#include <random>

#include "loopscope/core/alignment/teaser/CompatibilityGraph.hpp"
#include "support/SyntheticAlignment.hpp"

using namespace loopscope::core;

namespace {

Graph reference(const std::vector<Eigen::Vector3d>& s, const std::vector<Eigen::Vector3d>& t, double beta) {
  Graph g;
  g.adjacency.resize(s.size());
  for (std::size_t i = 0; i < s.size(); ++i)
    for (std::size_t j = 0; j < s.size(); ++j)
      if (i != j && std::abs((t[j] - t[i]).norm() - (s[j] - s[i]).norm()) <= 2.0 * beta)
        g.adjacency[i].push_back(static_cast<int>(j));
  return g;
}

void expectSameGraph(const std::vector<Eigen::Vector3d>& s, const std::vector<Eigen::Vector3d>& t, double beta) {
  const Graph want = reference(s, t, beta);
  const Graph got = buildCompatibilityGraph(s, t, beta);
  ASSERT_EQ(got.vertexCount(), want.vertexCount());
  for (std::size_t v = 0; v < want.vertexCount(); ++v) ASSERT_EQ(got.adjacency[v], want.adjacency[v]) << "row " << v;
}

TEST(CompatibilityGraph, EqualsTheDoublePrecisionTestOnEveryPair) {
  for (double outliers : {0.1, 0.5, 0.95}) {
    const auto set = loopscope::test::makeCorrespondences(700, outliers, 0.05, 5);
    expectSameGraph(set.corr.src, set.corr.tgt, 0.05);
  }
  // From 1500 vertices the rows run in parallel.
  const auto big = loopscope::test::makeCorrespondences(1600, 0.8, 0.05, 6);
  expectSameGraph(big.corr.src, big.corr.tgt, 0.05);
}

TEST(CompatibilityGraph, PairsOnTheBoundAndSurveyScaleCoordinatesAreDecidedExactly) {
  std::mt19937 rng(9);
  std::uniform_real_distribution<double> u(-20.0, 20.0);
  const double beta = 0.05;
  std::vector<Eigen::Vector3d> s, t;
  // UTM-like offsets (500 km east, 6000 km north): single precision alone would be off by metres.
  const Eigen::Vector3d utm(512345.0, 6123456.0, -40.0);
  for (int i = 0; i < 400; ++i) {
    const Eigen::Vector3d p(u(rng), u(rng), u(rng));
    s.push_back(p + utm);
    t.push_back(p + utm + Eigen::Vector3d(0.01, -0.02, 0.0));
  }
  // Pairs whose invariant gap is the bound to within 1e-9 m, on either side.
  for (int k = 0; k < 50; ++k) {
    const Eigen::Vector3d p(u(rng), u(rng), u(rng)), q(u(rng), u(rng), u(rng));
    const double d = (q - p).norm();
    const double gap = 2.0 * beta + (k % 2 ? 1e-9 : -1e-9);
    s.push_back(p + utm);
    s.push_back(q + utm);
    t.push_back(p + utm);
    t.push_back(p + utm + (q - p) * ((d + gap) / d));
  }
  expectSameGraph(s, t, beta);
}

}  // namespace
