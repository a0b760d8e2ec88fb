// `merge` and `report` over a results folder whose study.json is not a study stamp ({} or a
// shard that is not K/N) exit 1 naming the file, before writing anything (it was an assertion
// abort in the ci build, undefined behaviour in Release).
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "support/BatchRunner.hpp"
#include "support/TempDir.hpp"

using namespace loopscope;

namespace {
std::string resultsWithStamp(const test::TempDir& tmp, const std::string& name, const std::string& stamp) {
  const std::filesystem::path dir = tmp.path() / name;
  std::filesystem::create_directories(dir / "parts");
  std::ofstream(dir / "study.json") << stamp;
  std::ofstream(dir / "parts" / "lc-0000-lc0.json") << R"({"kind": "lc", "features": 7})";
  return dir.string();
}
}  // namespace

TEST(StudyStamp, MergeRefusesAForeignStampNamingItAndWritesNothing) {
  test::TempDir tmp;
  for (const auto& [name, stamp] : {std::pair{"empty", "{}"}, std::pair{"shard-abc", R"({"shard": "abc"})"},
                                    std::pair{"shard-7", R"({"shard": 7})"}, std::pair{"array", "[1, 2]"},
                                    // fuzz_results: units and settings but no config.detectors asserted in nlohmann
                                    std::pair{"no-detectors", R"({"units": {"lc": ["lc0"], "submap": []},
                                      "config": {"repeatability": {}}, "featureSettings": {}})"},
                                    std::pair{"profile-7", R"({"units": {"lc": [], "submap": []},
                                      "config": {"detectors": [], "descriptors": []},
                                      "featureSettings": {"profile": 7}})"}}) {
    SCOPED_TRACE(name);
    const std::string dir = resultsWithStamp(tmp, name, stamp);
    const std::string out = tmp.file(std::string("merged-") + name);
    auto r = test::runBatch("merge", dir + " --out " + out);
    EXPECT_EQ(r.rc, 1) << r.out;
    EXPECT_NE(r.out.find(dir + "/study.json"), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("not a loopscope study stamp"), std::string::npos) << r.out;
    EXPECT_FALSE(std::filesystem::exists(out)) << "nothing is written for a bad input";
  }
}
