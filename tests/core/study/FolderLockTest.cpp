// Issue 21, concurrency: one writer per output folder. A second study (or merge) on a results
// folder, or a second build into a dataset folder, is refused while the first runs; the lock
// goes with its process, so a killed run leaves none behind.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>

#include "loopscope/core/base/AtomicFile.hpp"
#include "loopscope/core/base/FileLock.hpp"
#include "loopscope/core/sim/SurveySimulator.hpp"
#include "loopscope/core/study/StudyRunner.hpp"
#include "support/BatchRunner.hpp"
#include "support/StudyFixtures.hpp"
#include "support/TempDir.hpp"

using namespace loopscope::core;
namespace fs = std::filesystem;

namespace {

TEST(FileLock, ASecondHolderIsRefusedUntilTheFirstLetsGo) {
  loopscope::test::TempDir tmp;
  auto first = FileLock::acquire(tmp.file("x.lock"), "thing X");
  ASSERT_TRUE(first.isOk()) << first.status().message();
  auto second = FileLock::acquire(tmp.file("x.lock"), "thing X");
  ASSERT_FALSE(second.isOk());
  EXPECT_NE(second.status().message().find("thing X is in use by another loopscope process"), std::string::npos)
      << second.status().message();
  { FileLock gone = std::move(*first); }  // released here
  EXPECT_TRUE(FileLock::acquire(tmp.file("x.lock"), "thing X").isOk());
  // A process that dies holding the lock does not keep it.
  const pid_t pid = fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    auto held = FileLock::acquire(tmp.file("y.lock"), "thing Y");
    _exit(held.isOk() ? 0 : 1);  // exits holding it
  }
  int status = 0;
  waitpid(pid, &status, 0);
  ASSERT_EQ(WEXITSTATUS(status), 0);
  EXPECT_TRUE(FileLock::acquire(tmp.file("y.lock"), "thing Y").isOk());
}

TEST(FileLock, AStudyOnAFolderAnotherStudyIsWritingIsRefused) {
  loopscope::test::TempDir tmp;
  loopscope::test::makeTinyStudyDataset(tmp.file("ds"));
  fs::create_directories(tmp.file("results"));
  study::StudyRunOptions o;
  o.datasetDir = tmp.file("ds");
  o.outDir = tmp.file("results");
  o.config = loopscope::test::tinyStudyConfig();
  o.jobs = 1;
  {
    auto other = FileLock::acquire(o.outDir, "results folder");  // what a running study holds
    ASSERT_TRUE(other.isOk());
    auto r = study::runStudy(o);
    ASSERT_FALSE(r.isOk());
    EXPECT_NE(r.status().message().find("is in use by another loopscope process"), std::string::npos)
        << r.status().message();
    EXPECT_FALSE(fs::exists(fs::path(o.outDir) / "parts")) << "the refused study wrote into the folder";
    auto m = study::mergeStudies({o.outDir}, o.outDir);
    EXPECT_FALSE(m.isOk());
  }
  EXPECT_TRUE(study::runStudy(o).isOk());
}

TEST(FileLock, ABuildIntoAFolderAnotherBuildIsWritingIsRefused) {
  loopscope::test::TempDir tmp;
  // The lock a running `build --out ds` holds beside its folder.
  auto other = FileLock::acquire(tmp.file(".ds.build-lock"), "dataset folder");
  ASSERT_TRUE(other.isOk());
  const auto r = loopscope::test::runBatch(
      "build", "--raw " + std::string(LOOPSCOPE_SOURCE_DIR) + "/tests/data --out " + tmp.file("ds"));
  EXPECT_EQ(r.rc, 1) << r.out;
  EXPECT_NE(r.out.find("is in use by another loopscope process"), std::string::npos) << r.out;
  EXPECT_FALSE(fs::exists(tmp.file("ds.partial")));
}

TEST(FileLock, SharedHoldersCoexistAndKeepAnExclusiveOneOut) {
  loopscope::test::TempDir tmp;
  auto a = FileLock::acquire(tmp.file("x.lock"), "dataset X", FileLock::Mode::Shared);
  auto b = FileLock::acquire(tmp.file("x.lock"), "dataset X", FileLock::Mode::Shared);
  ASSERT_TRUE(a.isOk() && b.isOk());
  EXPECT_FALSE(FileLock::acquire(tmp.file("x.lock"), "dataset X").isOk());
  *a = FileLock();
  *b = FileLock();
  auto writer = FileLock::acquire(tmp.file("x.lock"), "dataset X");
  ASSERT_TRUE(writer.isOk());
  auto reader = FileLock::acquire(tmp.file("x.lock"), "dataset X", FileLock::Mode::Shared);
  ASSERT_FALSE(reader.isOk());
  EXPECT_EQ(reader.status().code(), ErrorCode::InvalidInput);  // "in use", which the window warns about
  EXPECT_EQ(datasetLockPath(tmp.file("ds")), tmp.file(".ds.build-lock"));
  EXPECT_EQ(datasetLockPath(tmp.file("ds") + "/"), tmp.file(".ds.build-lock"));
}

TEST(FileLock, ABuildForceIsRefusedWhileAWindowHasTheDatasetOpen) {
  loopscope::test::TempDir tmp;
  auto s = sim::presetSettings("tiny", 5);
  ASSERT_TRUE(s.isOk());
  ASSERT_TRUE(sim::simulateSurvey(*s, tmp.file("raw")).isOk());
  const std::string args = "--raw " + tmp.file("raw") + " --no-color --force --out " + tmp.file("ds");
  ASSERT_EQ(loopscope::test::runBatch("build", args).rc, 0);
  const std::string manifest = *readWholeFile(tmp.file("ds/manifest.json"));
  {
    // What two open windows hold (MainWindow::onDatasetOpened).
    auto window1 = FileLock::acquire(datasetLockPath(tmp.file("ds")), "dataset", FileLock::Mode::Shared);
    auto window2 = FileLock::acquire(datasetLockPath(tmp.file("ds")), "dataset", FileLock::Mode::Shared);
    ASSERT_TRUE(window1.isOk() && window2.isOk());
    const auto r = loopscope::test::runBatch("build", args);
    EXPECT_EQ(r.rc, 1) << r.out;
    EXPECT_NE(r.out.find("open in a loopscope window"), std::string::npos) << r.out;
    EXPECT_NE(r.out.find(tmp.file("ds")), std::string::npos) << r.out;
    EXPECT_EQ(*readWholeFile(tmp.file("ds/manifest.json")), manifest);
    EXPECT_FALSE(fs::exists(tmp.file("ds.new")));
  }
  // Closed: the build replaces it.
  const auto again = loopscope::test::runBatch("build", args);
  EXPECT_EQ(again.rc, 0) << again.out;
  EXPECT_TRUE(fs::exists(tmp.file("ds/manifest.json")));
}

}  // namespace
