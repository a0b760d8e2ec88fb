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

/// Both forms, the adjacency lists and the bit matrix, against the double-precision test, with
/// each vector form of the pair loops this processor has (AVX-512, AVX2, scalar).
void expectSameGraphAt(const std::vector<Eigen::Vector3d>& s, const std::vector<Eigen::Vector3d>& t, double beta);
void expectSameGraph(const std::vector<Eigen::Vector3d>& s, const std::vector<Eigen::Vector3d>& t, double beta) {
  for (int widest : {2, 1, 0}) {
    SCOPED_TRACE("vector form " + std::to_string(widest));
    detail::setGraphVectorLimit(widest);
    expectSameGraphAt(s, t, beta);
  }
  detail::setGraphVectorLimit(2);
}
void expectSameGraphAt(const std::vector<Eigen::Vector3d>& s, const std::vector<Eigen::Vector3d>& t, double beta) {
  const Graph want = reference(s, t, beta);
  const Graph got = buildCompatibilityGraph(s, t, beta);
  ASSERT_EQ(got.vertexCount(), want.vertexCount());
  for (std::size_t v = 0; v < want.vertexCount(); ++v) ASSERT_EQ(got.adjacency[v], want.adjacency[v]) << "row " << v;
  DenseGraph dense;
  const std::size_t edges = buildCompatibilityGraph(s, t, beta, dense);
  ASSERT_EQ(dense.vertexCount(), want.vertexCount());
  std::size_t wantEdges = 0;
  for (std::size_t v = 0; v < want.vertexCount(); ++v) {
    std::vector<int> row;
    for (std::size_t u = 0; u < dense.vertexCount(); ++u)
      if (dense.hasEdge(static_cast<int>(v), static_cast<int>(u))) row.push_back(static_cast<int>(u));
    ASSERT_EQ(row, want.adjacency[v]) << "bit row " << v;
    wantEdges += row.size();
  }
  EXPECT_EQ(edges, wantEdges / 2);
  EXPECT_EQ(dense.edgeCount(), wantEdges / 2);
}

TEST(CompatibilityGraph, BitMatrixFormEqualsTheTestAtEverySizeAroundItsBlocks) {
  // 8 x 8 blocks and 64-bit words: sizes just below, at and above their edges, and the empty,
  // one- and two-point cases.
  for (std::size_t n : {0u, 1u, 2u, 7u, 8u, 9u, 15u, 16u, 17u, 63u, 64u, 65u, 100u, 127u, 128u, 129u, 200u, 256u}) {
    for (double outliers : {0.05, 0.5, 0.95}) {
      if (n == 0) {
        DenseGraph g;
        EXPECT_EQ(buildCompatibilityGraph({}, {}, 0.05, g), 0u);
        EXPECT_EQ(g.vertexCount(), 0u);
        continue;
      }
      const auto set = loopscope::test::makeCorrespondences(n, outliers, 0.05, static_cast<unsigned>(n));
      SCOPED_TRACE("n " + std::to_string(n) + " outliers " + std::to_string(outliers));
      expectSameGraph(set.corr.src, set.corr.tgt, 0.05);
    }
  }
  // Coincident points (a zero distance on both sides is an edge).
  std::vector<Eigen::Vector3d> s(12, Eigen::Vector3d(1.0, 2.0, 3.0)), t(12, Eigen::Vector3d(-4.0, 0.5, 9.0));
  s[5].x() += 3.0;
  expectSameGraph(s, t, 0.05);
}

TEST(CompatibilityGraph, PairsCloserThanTwiceTheBoundAndTinyOrHugeScenesAreDecidedExactly) {
  // The vector test squares distances instead of taking roots and hands pairs with both
  // distances within about twice the bound to the double-precision test; clusters of points a
  // few centimetres apart (keypoints on one boulder) put many pairs there, with gaps on both
  // sides of the bound. Then scenes of 1 cm and of 20 km around the bound's scale.
  std::mt19937 rng(31);
  const double beta = 0.05;
  for (double scale : {0.01, 0.15, 0.3, 5.0, 2e4}) {
    std::uniform_real_distribution<double> u(-scale, scale), jitter(-2.5 * beta, 2.5 * beta);
    std::vector<Eigen::Vector3d> s, t;
    for (int i = 0; i < 150; ++i) {
      const Eigen::Vector3d p(u(rng), u(rng), u(rng));
      s.push_back(p);
      t.push_back(p + Eigen::Vector3d(jitter(rng), jitter(rng), jitter(rng)));
    }
    SCOPED_TRACE("scale " + std::to_string(scale));
    expectSameGraph(s, t, beta);
  }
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
