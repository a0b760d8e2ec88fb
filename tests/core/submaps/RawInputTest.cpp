// Issue 21: a raw survey that would lose data or invent it is refused before anything is
// written, naming the file; a build that stops part-way leaves nothing that looks like a dataset.
#include <gtest/gtest.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <regex>

#include "loopscope/core/base/AtomicFile.hpp"
#include "loopscope/core/dataset/Dataset.hpp"
#include "loopscope/core/raw/RawSurveyIO.hpp"
#include "loopscope/core/sim/SurveySimulator.hpp"
#include "loopscope/core/submaps/DatasetBuilder.hpp"
#include "support/BatchRunner.hpp"
#include "support/KillAndDiskFull.hpp"
#include "support/TempDir.hpp"

using namespace loopscope::core;
using namespace loopscope::core::submaps;
namespace fs = std::filesystem;
using loopscope::test::filesUnder;

namespace {

class RawInput : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    tmp_ = new loopscope::test::TempDir;
    auto s = sim::presetSettings("tiny", 5);
    ASSERT_TRUE(s.isOk());
    ASSERT_TRUE(sim::simulateSurvey(*s, (tmp_->path() / "raw").string()).isOk());
  }
  static void TearDownTestSuite() {
    delete tmp_;
    tmp_ = nullptr;
  }
  /// A fresh copy of the tiny survey to break.
  void SetUp() override {
    raw_ = work_.path() / "raw";
    fs::copy(tmp_->path() / "raw", raw_, fs::copy_options::recursive);
  }
  std::string read(const char* name) const { return *readWholeFile((raw_ / name).string()); }
  void write(const char* name, const std::string& text) const {
    ASSERT_TRUE(writeFileAtomically((raw_ / name).string(), text).isOk());
  }
  /// Builds into work/ds and expects a refusal naming `file` and containing `words`; nothing is left.
  void expectRefused(const std::string& file, const std::string& words) const {
    const fs::path out = work_.path() / "ds";
    auto built = buildDataset(raw_.string(), out.string(), BuildSettings{});
    ASSERT_FALSE(built.isOk());
    const std::string msg = built.status().message();
    EXPECT_NE(msg.find(file), std::string::npos) << msg;
    EXPECT_NE(msg.find(words), std::string::npos) << msg;
    EXPECT_FALSE(fs::exists(out));
    EXPECT_FALSE(fs::exists(out.string() + ".partial"));
  }

  static loopscope::test::TempDir* tmp_;
  loopscope::test::TempDir work_;
  fs::path raw_;
};
loopscope::test::TempDir* RawInput::tmp_ = nullptr;

TEST_F(RawInput, TwoLoopEventsWithOneIdAreRefusedInsteadOfOverwritingTheFirst) {
  auto events = raw::readEvents((raw_ / raw::RawPaths::kEvents).string());
  ASSERT_TRUE(events.isOk());
  ASSERT_GE(events->size(), 1u);
  events->push_back(events->front());
  events->back().tSource += 1.0;
  ASSERT_TRUE(raw::writeEvents((raw_ / raw::RawPaths::kEvents).string(), *events).isOk());
  expectRefused(raw::RawPaths::kEvents, "two loop events have the id '" + events->front().id + "'");
}

TEST_F(RawInput, AnEventIdThatIsNotAFileNameIsRefused) {
  auto events = raw::readEvents((raw_ / raw::RawPaths::kEvents).string());
  ASSERT_TRUE(events.isOk());
  (*events)[0].id = "../outside";
  ASSERT_TRUE(raw::writeEvents((raw_ / raw::RawPaths::kEvents).string(), *events).isOk());
  expectRefused(raw::RawPaths::kEvents, "names the submap files");
}

TEST_F(RawInput, CameraIntrinsicsAndLaserSettingsAreChecked) {
  const std::string survey = read(raw::RawPaths::kSurvey);
  const std::string zeroFx = std::regex_replace(survey, std::regex("\"fx\": [0-9.]+"), "\"fx\": 0.0");
  ASSERT_NE(zeroFx, survey);
  write(raw::RawPaths::kSurvey, zeroFx);
  expectRefused(raw::RawPaths::kSurvey, "fx and fy must be positive");

  const std::string wideFan =
      std::regex_replace(survey, std::regex("\"fan_angle_deg\": [0-9.]+"), "\"fan_angle_deg\": 400.0");
  ASSERT_NE(wideFan, survey);
  write(raw::RawPaths::kSurvey, wideFan);
  expectRefused(raw::RawPaths::kSurvey, "fan_angle_deg");
}

TEST_F(RawInput, ALaserLogWhoseLinesDisagreeWithTheSurveyIsRefused) {
  const std::string survey = read(raw::RawPaths::kSurvey);
  const std::string more =
      std::regex_replace(survey, std::regex("\"points_per_line\": [0-9]+"), "\"points_per_line\": 7");
  ASSERT_NE(more, survey);
  write(raw::RawPaths::kSurvey, more);
  expectRefused(raw::RawPaths::kLaser, "points_per_line 7");
}

TEST_F(RawInput, FrameRowsNeedAKnownCameraAndAWholeTime) {
  const std::string frames = read(raw::RawPaths::kFrames);
  write(raw::RawPaths::kFrames, frames + "12.5x,cam0,images/x.png\n");
  expectRefused(raw::RawPaths::kFrames, "bad time '12.5x'");
  write(raw::RawPaths::kFrames, frames + "12.5,periscope,images/x.png\n");
  expectRefused(raw::RawPaths::kFrames, "names camera 'periscope'");
}

TEST_F(RawInput, ABuildStoppedPartWayIsRedoneByTheSameCommand) {
  const fs::path out = work_.path() / "ds";
  // What a build killed part-way leaves: submaps in DIR.partial and no DIR.
  fs::create_directories(out.string() + ".partial/submaps");
  std::ofstream(out.string() + ".partial/submaps/lc001_target.pcd") << "half a file";
  BuildSettings settings;
  settings.colorize = false;
  auto built = buildDataset(raw_.string(), out.string(), settings);
  ASSERT_TRUE(built.isOk()) << built.status().message();
  EXPECT_FALSE(fs::exists(out.string() + ".partial"));
  auto ds = Dataset::open(out.string());
  ASSERT_TRUE(ds.isOk()) << ds.status().message();
  EXPECT_EQ(ds->manifest().loopClosures.size(), built->built);
  // A cancelled build leaves neither the dataset nor the partial folder.
  CancelToken cancel;
  cancel.cancel();
  auto stopped = buildDataset(raw_.string(), (work_.path() / "ds2").string(), settings, {}, cancel);
  ASSERT_FALSE(stopped.isOk());
  EXPECT_FALSE(fs::exists(work_.path() / "ds2"));
  EXPECT_FALSE(fs::exists(work_.path() / "ds2.partial"));
  // An occupied folder is never written into.
  auto again = buildDataset(raw_.string(), out.string(), settings);
  ASSERT_FALSE(again.isOk());
  EXPECT_NE(again.status().message().find("exists and is not empty"), std::string::npos);
  EXPECT_TRUE(Dataset::open(out.string()).isOk());
}

TEST_F(RawInput, BuildKilledAtRandomPointsThenRerunEqualsAnUninterruptedBuild) {
  const std::string args = "--raw " + raw_.string() + " --no-color --jobs 1 --out ";
  const fs::path reference = work_.path() / "reference";
  const auto t0 = std::chrono::steady_clock::now();
  const auto ref = loopscope::test::runBatch("build", args + reference.string());
  const double wholeMs = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  ASSERT_EQ(ref.rc, 0) << ref.out;
  const auto expected = filesUnder(reference);
  ASSERT_GE(expected.size(), 3u);
  for (double fraction : {0.35, 0.6, 0.85}) {  // of an uninterrupted build's time
    const int delayMs = static_cast<int>(fraction * wholeMs);
    const fs::path out = work_.path() / ("killed" + std::to_string(delayMs));
    loopscope::test::batchKilledAfter(
        {"build", "--raw", raw_.string(), "--no-color", "--jobs", "1", "--out", out.string()}, delayMs);
    // Whatever the kill left, it is not a dataset, and the same command finishes the job.
    if (fs::exists(out)) {  // the kill came after the rename: a whole dataset, nothing to redo
      EXPECT_TRUE(Dataset::open(out.string()).isOk()) << "a half-built dataset at " << out;
      EXPECT_EQ(filesUnder(out), expected);
      std::cout << "killed after " << delayMs << " ms: the build had finished\n";
      continue;
    }
    const bool partialLeft = fs::exists(out.string() + ".partial");
    const auto again = loopscope::test::runBatch("build", args + out.string());
    ASSERT_EQ(again.rc, 0) << again.out;
    EXPECT_FALSE(fs::exists(out.string() + ".partial"));
    EXPECT_EQ(filesUnder(out), expected) << "killed after " << delayMs << " ms";
    std::cout << "killed after " << delayMs << " ms: " << (partialLeft ? "DIR.partial left, " : "nothing left, ")
              << "redone by the same command\n";
  }
}

TEST_F(RawInput, ABuildIntoAFullDiskExitsOneNamingThePathAndLeavesNothing) {
  loopscope::test::SmallDisk disk(work_.path() / "small-disk", "64k");
  if (!disk.mounted()) GTEST_SKIP() << disk.why();
  const fs::path out = disk.path() / "ds";
  const auto r = loopscope::test::runBatch("build", "--raw " + raw_.string() + " --no-color --out " + out.string());
  auto left = filesUnder(disk.path());
  left.erase(".ds.build-lock");  // the (empty) lock file of the build; no data
  EXPECT_EQ(r.rc, 1) << r.out;
  EXPECT_NE(r.out.find(out.string()), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("No space left on device"), std::string::npos) << r.out;
  EXPECT_TRUE(left.empty()) << "left on the full disk: " << left.begin()->first;
}

}  // namespace
