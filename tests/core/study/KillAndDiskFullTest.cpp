// Issue 21, the kill / disk-full matrix (docs/reliability.md): every batch command that writes is
// killed with SIGKILL at seeded points of an uninterrupted run's time; the same command then ends
// with the outputs of an uninterrupted run (timing columns aside), and no half-written file is
// ever in place. On a full file system each exits 1 naming the path and leaves nothing partial.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <iostream>

#include "loopscope/core/base/AtomicFile.hpp"
#include "loopscope/core/dataset/Dataset.hpp"
#include "loopscope/core/dataset/ManifestFile.hpp"
#include "support/BatchRunner.hpp"
#include "support/KillAndDiskFull.hpp"
#include "support/StudyFixtures.hpp"
#include "support/TempDir.hpp"

using namespace loopscope::core;
using loopscope::test::batchKilledAfter;
using loopscope::test::filesUnder;
using loopscope::test::killDelaysMs;
using loopscope::test::runBatch;
using loopscope::test::SmallDisk;
using loopscope::test::tempFilesUnder;
using loopscope::test::timedBatch;
namespace fs = std::filesystem;

namespace {

/// The study's tables (every CSV under a results folder) without their *_ms columns.
std::map<std::string, std::string> studyTables(const fs::path& results) {
  std::map<std::string, std::string> out;
  for (const auto& [name, bytes] : filesUnder(results)) {
    if (name.size() > 4 && name.substr(name.size() - 4) == ".csv" && name.rfind("parts/", 0) != 0)
      out[name] = loopscope::test::withoutTimings(bytes);
  }
  return out;
}

/// Each loop closure's verdict as a rule decided it, without when.
std::map<std::string, std::string> verdicts(const fs::path& dataset) {
  std::map<std::string, std::string> out;
  auto ds = Dataset::open(dataset.string());
  EXPECT_TRUE(ds.isOk()) << "killed verdicts left a dataset that does not open: " << ds.status().message();
  if (!ds) return out;
  for (const auto& lc : ds->manifest().loopClosures) {
    if (!lc.verdict) continue;
    out[lc.id] = std::string(toString(lc.verdict->decision)) + " " + lc.verdict->decidedBy + " inliers " +
                 std::to_string(lc.verdict->alignment.coarseInliers);
  }
  return out;
}

class KillAndDiskFull : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    tmp_ = new loopscope::test::TempDir;
    loopscope::test::makeTinyStudyDataset(tmp_->file("ds"));
    std::ofstream(tmp_->file("study.json")) << loopscope::test::tinyStudyConfig().toJson();
  }
  static void TearDownTestSuite() {
    delete tmp_;
    tmp_ = nullptr;
  }
  static std::string dataset() { return tmp_->file("ds"); }
  static std::string config() { return tmp_->file("study.json"); }
  std::vector<std::string> studyArgs(const fs::path& out, const std::string& shard = "1/1") const {
    return {"study", dataset(), "--out", out.string(), "--config", config(), "--jobs", "1", "--shard", shard};
  }
  /// A complete results folder of the tiny study (made once per test that needs one).
  fs::path completeResults(const std::string& name) const {
    const fs::path out = work_.path() / name;
    EXPECT_EQ(timedBatch(studyArgs(out)).rc, 0);
    return out;
  }

  static loopscope::test::TempDir* tmp_;
  loopscope::test::TempDir work_;
};
loopscope::test::TempDir* KillAndDiskFull::tmp_ = nullptr;

TEST_F(KillAndDiskFull, SimulateKilledAtRandomPointsThenRerunEqualsAnUninterruptedRun) {
  auto args = [&](const fs::path& out) {
    return std::vector<std::string>{"simulate", "--preset", "tiny", "--seed", "3", "--out", out.string()};
  };
  const fs::path reference = work_.path() / "reference";
  const auto whole = timedBatch(args(reference));
  ASSERT_EQ(whole.rc, 0);
  const auto expected = filesUnder(reference);
  ASSERT_GE(expected.size(), 4u);
  for (double delay : killDelaysMs(whole.ms, {1, 2, 3})) {
    const fs::path out = work_.path() / ("killed" + std::to_string(static_cast<int>(delay)));
    const bool stopped = batchKilledAfter(args(out), delay);
    // What a kill leaves is never taken as a raw survey: DIR.partial, or the finished DIR.
    if (fs::exists(out)) {
      EXPECT_EQ(filesUnder(out), expected) << "a half-written survey at " << out;
    } else {
      ASSERT_EQ(timedBatch(args(out)).rc, 0) << "rerun after a kill at " << delay << " ms";
    }
    EXPECT_FALSE(fs::exists(out.string() + ".partial"));
    EXPECT_EQ(filesUnder(out), expected) << "killed at " << delay << " ms";
    std::cout << "simulate killed at " << static_cast<int>(delay) << " of " << static_cast<int>(whole.ms) << " ms"
              << (stopped ? "" : " (had finished)") << ": rerun identical\n";
  }
}

TEST_F(KillAndDiskFull, StudyKilledAtRandomPointsThenRerunGivesTheTablesOfAnUninterruptedRun) {
  const fs::path reference = work_.path() / "reference";
  const auto whole = timedBatch(studyArgs(reference));
  ASSERT_EQ(whole.rc, 0);
  const auto expected = studyTables(reference);
  ASSERT_GE(expected.size(), 3u);
  for (double delay : killDelaysMs(whole.ms, {11, 12, 13})) {
    const fs::path out = work_.path() / ("killed" + std::to_string(static_cast<int>(delay)));
    const bool stopped = batchKilledAfter(studyArgs(out), delay);
    if (stopped && fs::exists(out / "summary.json")) {
      // A summary is only written last: if it is there, every table beside it is whole.
      EXPECT_EQ(studyTables(out), expected) << "tables beside a summary.json are not complete at " << delay;
    }
    ASSERT_EQ(timedBatch(studyArgs(out)).rc, 0) << "rerun after a kill at " << delay << " ms";
    EXPECT_EQ(studyTables(out), expected) << "killed at " << delay << " ms";
    EXPECT_TRUE(tempFilesUnder(out).empty()) << tempFilesUnder(out).front();
    std::cout << "study killed at " << static_cast<int>(delay) << " of " << static_cast<int>(whole.ms) << " ms"
              << (stopped ? "" : " (had finished)") << ": rerun gave identical tables\n";
  }
}

TEST_F(KillAndDiskFull, MergeKilledAtRandomPointsThenRerunGivesTheTablesOfAnUninterruptedMerge) {
  const fs::path a = work_.path() / "shard1", b = work_.path() / "shard2";
  ASSERT_EQ(timedBatch(studyArgs(a, "1/2")).rc, 0);
  ASSERT_EQ(timedBatch(studyArgs(b, "2/2")).rc, 0);
  auto args = [&](const fs::path& out) {
    return std::vector<std::string>{"merge", a.string(), b.string(), "--out", out.string()};
  };
  const fs::path reference = work_.path() / "merged";
  const auto whole = timedBatch(args(reference));
  ASSERT_EQ(whole.rc, 0);
  const auto expected = studyTables(reference);
  ASSERT_EQ(expected, studyTables(completeResults("unsharded"))) << "merged shards differ from one whole study";
  for (double delay : killDelaysMs(whole.ms, {21, 22, 23})) {
    const fs::path out = work_.path() / ("killed" + std::to_string(static_cast<int>(delay)));
    batchKilledAfter(args(out), delay);
    ASSERT_EQ(timedBatch(args(out)).rc, 0) << "rerun after a kill at " << delay << " ms";
    EXPECT_EQ(studyTables(out), expected) << "killed at " << delay << " ms";
    EXPECT_TRUE(tempFilesUnder(out).empty());
  }
}

TEST_F(KillAndDiskFull, ReportKilledAtRandomPointsThenRerunEqualsAnUninterruptedReport) {
  const fs::path results = completeResults("results");
  const auto whole = timedBatch({"report", results.string()});
  ASSERT_EQ(whole.rc, 0);
  const std::string html = filesUnder(results).at("report.html");
  ASSERT_GT(fs::file_size(results / "report.pdf"), 10000u);
  for (double delay : killDelaysMs(whole.ms, {31, 32, 33})) {
    fs::remove(results / "report.html");
    fs::remove(results / "report.pdf");
    const bool stopped = batchKilledAfter({"report", results.string()}, delay);
    // Either file is whole or absent: the HTML is the uninterrupted one, the PDF opens (%%EOF).
    const auto left = filesUnder(results);
    if (left.count("report.html")) {
      EXPECT_EQ(left.at("report.html"), html) << "killed at " << delay;
    }
    if (left.count("report.pdf")) {
      EXPECT_NE(left.at("report.pdf").rfind("%%EOF"), std::string::npos);
    }
    // A kill between a temporary file's write and its rename leaves it; the next report removes it.
    ASSERT_EQ(timedBatch({"report", results.string()}).rc, 0);
    EXPECT_TRUE(tempFilesUnder(results).empty()) << tempFilesUnder(results).front();
    EXPECT_EQ(filesUnder(results).at("report.html"), html);
    std::cout << "report killed at " << static_cast<int>(delay) << " of " << static_cast<int>(whole.ms) << " ms"
              << (stopped ? "" : " (had finished)") << ": " << (left.count("report.html") ? "html" : "no html")
              << (left.count("report.pdf") ? " + pdf" : "") << " left, rerun identical\n";
  }
}

TEST_F(KillAndDiskFull, VerdictsKilledAtRandomPointsLeaveAManifestThatOpensAndTheRerunDecidesTheSame) {
  auto args = [&](const fs::path& ds) {
    return std::vector<std::string>{"verdicts", ds.string(), "--detector", "ISS", "--descriptor", "FPFH"};
  };
  const fs::path reference = work_.path() / "reference";
  fs::copy(dataset(), reference, fs::copy_options::recursive);
  const auto whole = timedBatch(args(reference));
  ASSERT_TRUE(whole.rc == 0 || whole.rc == 3) << whole.rc;  // 3: some could not be aligned
  const auto expected = verdicts(reference);
  ASSERT_EQ(expected.size(), 3u);
  for (double delay : killDelaysMs(whole.ms, {41, 42, 43})) {
    const fs::path ds = work_.path() / ("killed" + std::to_string(static_cast<int>(delay)));
    fs::copy(dataset(), ds, fs::copy_options::recursive);
    batchKilledAfter(args(ds), delay);
    const auto decided = verdicts(ds);  // opens: the manifest is the old or the new one, never half
    for (const auto& [id, v] : decided) EXPECT_EQ(v, expected.at(id)) << id;
    // A kill between the manifest's temporary write and its rename leaves that file (seen once on
    // a loaded machine); the next write of the manifest removes it.
    const auto again = timedBatch(args(ds));
    EXPECT_TRUE(tempFilesUnder(ds).empty()) << tempFilesUnder(ds).front();
    EXPECT_EQ(again.rc, whole.rc);
    EXPECT_EQ(verdicts(ds), expected) << "killed at " << delay << " ms after " << decided.size() << " verdicts";
    std::cout << "verdicts killed at " << static_cast<int>(delay) << " of " << static_cast<int>(whole.ms)
              << " ms: " << decided.size() << " of 3 saved, rerun decided the rest the same\n";
  }
}

TEST_F(KillAndDiskFull, TempFilesOfKilledWritersAreRemovedAndALiveWritersAreKept) {
  const pid_t dead = fork();
  ASSERT_GE(dead, 0);
  if (dead == 0) _exit(0);
  waitpid(dead, nullptr, 0);
  const fs::path dir = work_.path() / "results";
  fs::create_directories(dir / "parts");
  const std::string deadTmp = ".features.csv.tmp-" + std::to_string(dead) + "-1f2e";
  const std::string liveTmp = ".pipeline.csv.tmp-" + std::to_string(getpid()) + "-3c4d";
  for (const fs::path& p : {dir / deadTmp, dir / "parts" / deadTmp, dir / liveTmp, dir / "features.csv",
                            dir / ".hidden-but-not-ours", dir / "x.tmp-12-ab"})
    std::ofstream(p) << "x";
  EXPECT_EQ(removeStaleTempFiles(dir.string()), 1u);
  EXPECT_FALSE(fs::exists(dir / deadTmp));
  EXPECT_TRUE(fs::exists(dir / "parts" / deadTmp));  // not recursive
  EXPECT_EQ(removeStaleTempFiles(dir.string(), true), 1u);
  EXPECT_FALSE(fs::exists(dir / "parts" / deadTmp));
  for (const char* kept : {"features.csv", ".hidden-but-not-ours", "x.tmp-12-ab"}) EXPECT_TRUE(fs::exists(dir / kept));
  EXPECT_TRUE(fs::exists(dir / liveTmp)) << "a living writer's temporary file was removed";
}

// --- disk full -------------------------------------------------------------------------------

TEST_F(KillAndDiskFull, SimulateOntoAFullDiskExitsOneNamingThePathAndLeavesNothing) {
  SmallDisk disk(work_.path() / "disk", "64k");
  if (!disk.mounted()) GTEST_SKIP() << disk.why();
  const fs::path out = disk.path() / "raw";
  const auto r = runBatch("simulate", "--preset tiny --out " + out.string());
  EXPECT_EQ(r.rc, 1) << r.out;
  EXPECT_NE(r.out.find(out.string()), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("No space left on device"), std::string::npos) << r.out;
  EXPECT_TRUE(filesUnder(disk.path()).empty()) << filesUnder(disk.path()).begin()->first;
}

TEST_F(KillAndDiskFull, StudyOntoAFullDiskExitsOneNamingThePathAndLeavesNoTables) {
  SmallDisk disk(work_.path() / "disk", "16k");
  if (!disk.mounted()) GTEST_SKIP() << disk.why();
  const fs::path out = disk.path() / "results";
  const auto r = runBatch("study", dataset() + " --out " + out.string() + " --config " + config() + " --jobs 1");
  EXPECT_EQ(r.rc, 1) << r.out;
  EXPECT_NE(r.out.find(out.string()), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("No space left on device"), std::string::npos) << r.out;
  const auto left = filesUnder(out);
  EXPECT_EQ(left.count("summary.json"), 0u);
  EXPECT_TRUE(studyTables(out).empty()) << studyTables(out).begin()->first;
  EXPECT_TRUE(tempFilesUnder(out).empty()) << tempFilesUnder(out).front();
}

TEST_F(KillAndDiskFull, MergeOntoAFullDiskExitsOneNamingThePathAndLeavesNoTables) {
  const fs::path a = work_.path() / "shard1", b = work_.path() / "shard2";
  ASSERT_EQ(timedBatch(studyArgs(a, "1/2")).rc, 0);
  ASSERT_EQ(timedBatch(studyArgs(b, "2/2")).rc, 0);
  SmallDisk disk(work_.path() / "disk", "16k");
  if (!disk.mounted()) GTEST_SKIP() << disk.why();
  const fs::path out = disk.path() / "merged";
  const auto r = runBatch("merge", a.string() + " " + b.string() + " --out " + out.string());
  EXPECT_EQ(r.rc, 1) << r.out;
  EXPECT_NE(r.out.find(out.string()), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("No space left on device"), std::string::npos) << r.out;
  EXPECT_EQ(filesUnder(out).count("summary.json"), 0u);
  EXPECT_TRUE(studyTables(out).empty()) << studyTables(out).begin()->first;
  EXPECT_TRUE(tempFilesUnder(out).empty()) << tempFilesUnder(out).front();
}

TEST_F(KillAndDiskFull, ReportOntoAFullDiskExitsOneNamingThePathAndLeavesNoReport) {
  const fs::path complete = completeResults("results");
  SmallDisk disk(work_.path() / "disk", "8m");
  if (!disk.mounted()) GTEST_SKIP() << disk.why();
  const fs::path results = disk.path() / "results";
  fs::copy(complete, results, fs::copy_options::recursive);
  const auto before = filesUnder(results);
  disk.fill();
  const auto r = runBatch("report", results.string());
  EXPECT_EQ(r.rc, 1) << r.out;
  EXPECT_NE(r.out.find((results / "report.").string()), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("No space left on device"), std::string::npos) << r.out;
  EXPECT_EQ(filesUnder(results), before) << "the results folder changed";
}

TEST_F(KillAndDiskFull, VerdictsAndCategoriesOnAFullDiskFailNamingTheManifestAndLeaveItAsItWas) {
  SmallDisk disk(work_.path() / "disk", "8m");
  if (!disk.mounted()) GTEST_SKIP() << disk.why();
  const fs::path ds = disk.path() / "ds";
  fs::copy(dataset(), ds, fs::copy_options::recursive);
  const auto before = filesUnder(ds);
  disk.fill();
  const auto r = runBatch("verdicts", ds.string() + " --detector ISS --descriptor FPFH");
  EXPECT_EQ(r.rc, 1) << r.out;
  EXPECT_NE(r.out.find((ds / "manifest.json").string()), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("No space left on device"), std::string::npos) << r.out;
  EXPECT_EQ(filesUnder(ds), before);
  // A category change in the GUI is saved the same way (ManifestFile): an error, the file unchanged.
  auto mf = ManifestFile::open(ds.string());
  ASSERT_TRUE(mf.isOk()) << mf.status().message();
  CategoryLabel label;
  label.category = SceneCategory::Structured;
  ASSERT_TRUE(mf->setLabel("lc0", label).isOk());
  auto saved = mf->save();
  ASSERT_FALSE(saved.isOk());
  EXPECT_NE(saved.status().message().find("manifest.json"), std::string::npos) << saved.status().message();
  EXPECT_EQ(filesUnder(ds), before);
}

}  // namespace
