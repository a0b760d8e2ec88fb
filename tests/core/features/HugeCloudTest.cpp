// Issue 21, huge inputs: a submap above --max-points is voxel-downsampled (both submaps, one
// leaf) with a note saying so; the feature stages print progress from inside PCL's loops; SIGTERM
// stops a match within seconds, and a second signal at once.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <regex>
#include <string>

#include "loopscope/core/cloud/CloudOps.hpp"
#include "loopscope/core/dataset/Dataset.hpp"
#include "loopscope/core/io/CloudIO.hpp"
#include "support/BatchRunner.hpp"
#include "support/TempDir.hpp"
#include "support/TwoSubmapDataset.hpp"

using namespace loopscope::core;

namespace {

/// A side x side grid at `spacing` metres over a rolling, bumpy floor: a surface like a submap.
Cloud wavySurface(int side, double spacing) {
  Cloud c;
  c.points.reserve(static_cast<std::size_t>(side) * static_cast<std::size_t>(side));
  for (int i = 0; i < side; ++i) {
    for (int j = 0; j < side; ++j) {
      const double x = i * spacing, y = j * spacing;
      const double z = 0.2 * std::sin(1.7 * x) * std::cos(1.1 * y) + 0.05 * std::sin(9.0 * x + 4.0 * y) +
                       0.15 * std::exp(-((x - 1.0) * (x - 1.0) + (y - 1.5) * (y - 1.5)) / 0.05);
      c.points.emplace_back(static_cast<float>(x), static_cast<float>(y), static_cast<float>(z));
    }
  }
  return c;
}

/// A dataset of one loop closure: the surface and itself moved by 3 cm (prior identity).
void makeDataset(const loopscope::test::TempDir& tmp, int side, double spacing) {
  const Cloud a = wavySurface(side, spacing);
  Cloud b = a;
  for (auto& p : b.points) p.x() += 0.03f;
  ASSERT_TRUE(saveCloudPcd(tmp.file("a.pcd"), a).isOk());
  ASSERT_TRUE(saveCloudPcd(tmp.file("b.pcd"), b).isOk());
  Dataset ds = loopscope::test::twoSubmapDataset(tmp.path().string(), "huge", "a", "a.pcd", "b", "b.pcd");
  LoopClosure lc;
  lc.id = "lc1";
  lc.sourceSubmap = "b";
  lc.targetSubmap = "a";
  ds.manifest().loopClosures = {lc};
  ASSERT_TRUE(ds.save().isOk());
}

TEST(HugeClouds, VoxelForMaxPointsFitsAndIsCloseToTheSmallestLeafThatWould) {
  const Cloud c = wavySurface(600, 0.01);  // 360,000 points
  for (std::size_t most : {100000u, 20000u, 3000u}) {
    auto leaf = voxelForMaxPoints(c, most);
    ASSERT_TRUE(leaf.isOk()) << leaf.status().message();
    ASSERT_GT(*leaf, 0.0);
    EXPECT_LE(voxelDownsample(c, *leaf)->size(), most) << "leaf " << *leaf;
    EXPECT_GT(voxelDownsample(c, *leaf / 1.25)->size(), most) << "leaf " << *leaf << " is far larger than needed";
  }
  EXPECT_EQ(*voxelForMaxPoints(c, c.size()), 0.0);  // small enough already
  EXPECT_FALSE(voxelForMaxPoints(c, 0).isOk());
  EXPECT_EQ(*voxelForMaxPoints(Cloud{}, 10), 0.0);
}

TEST(HugeClouds, MatchAboveMaxPointsDownsamplesBothWithANoteAndShowsProgress) {
  loopscope::test::TempDir tmp;
  makeDataset(tmp, 400, 0.01);  // 160,000 points a side
  const auto r =
      loopscope::test::runBatch("match", tmp.path().string() + " --detector ISS --descriptor FPFH --max-points 20000");
  ASSERT_TRUE(r.rc == 0 || r.rc == 3) << r.out;
  EXPECT_NE(r.out.find("note: the source has 160000 points, more than --max-points 20000"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("both submaps voxel-downsampled at"), std::string::npos) << r.out;
  std::smatch m;
  ASSERT_TRUE(std::regex_search(r.out, m, std::regex(R"(source\s+(\d+) points)"))) << r.out;
  EXPECT_LE(std::stoul(m[1]), 20000u);
  EXPECT_GT(std::stoul(m[1]), 20000u / 2) << "downsampled far more than needed";
  // Progress from inside the loops (stderr is not a terminal: a line per 5 %).
  EXPECT_NE(r.out.find("source normals:"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("neighbour searches"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("FPFH descriptors"), std::string::npos) << r.out;
  // --max-points 0 keeps every point.
  const auto all = loopscope::test::runBatch(
      "match", tmp.path().string() + " --detector ISS --descriptor FPFH --max-points 0 --voxel 0.02");
  EXPECT_EQ(all.out.find("more than --max-points"), std::string::npos) << all.out;
  EXPECT_EQ(
      loopscope::test::runBatch("match", tmp.path().string() + " --detector ISS --descriptor FPFH --max-points -1").rc,
      2);
}

TEST(HugeClouds, SigtermStopsAMatchInsidePclsLoopsWithinSeconds) {
  loopscope::test::TempDir tmp;
  makeDataset(tmp, 1000, 0.005);  // 1,000,000 points a side: tens of seconds of work
  int pipeFd[2];
  ASSERT_EQ(pipe(pipeFd), 0);
  const std::string dir = tmp.path().string();
  const pid_t pid = fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    dup2(pipeFd[1], 2);
    const int devnull = ::open("/dev/null", O_WRONLY);
    dup2(devnull, 1);
    close(pipeFd[0]);
    execl(LOOPSCOPE_BATCH_EXE, LOOPSCOPE_BATCH_EXE, "match", dir.c_str(), "--detector", "ISS", "--descriptor", "SHOT",
          static_cast<char*>(nullptr));
    _exit(127);
  }
  close(pipeFd[1]);
  // Wait for a progress line from inside a PCL loop, then SIGTERM.
  std::string err;
  char buf[512];
  while (err.find("neighbour searches") == std::string::npos) {
    const ssize_t n = read(pipeFd[0], buf, sizeof(buf));
    if (n <= 0) break;
    err.append(buf, static_cast<std::size_t>(n));
  }
  ASSERT_NE(err.find("neighbour searches"), std::string::npos) << "no progress from inside the loop:\n" << err;
  const auto t0 = std::chrono::steady_clock::now();
  kill(pid, SIGTERM);
  while (true) {
    const ssize_t n = read(pipeFd[0], buf, sizeof(buf));
    if (n <= 0) break;
    err.append(buf, static_cast<std::size_t>(n));
  }
  int status = 0;
  waitpid(pid, &status, 0);
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  close(pipeFd[0]);
  ASSERT_TRUE(WIFEXITED(status)) << "ended by a signal:\n" << err;
  EXPECT_EQ(WEXITSTATUS(status), 130) << err;
  EXPECT_LT(s, 5.0) << "SIGTERM took " << s << " s to stop the match";
  EXPECT_NE(err.find("again to stop at once"), std::string::npos) << err;
  std::cout << "match on 10^6 points stopped " << s << " s after SIGTERM\n";
}

}  // namespace
