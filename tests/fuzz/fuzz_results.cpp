// Study results folders, as `report` and `merge` read them: the input is a small archive of the
// folder's files (each: one byte naming the file, three bytes of length, little-endian, then its
// bytes; tools/make_seeds.py packs real results folders this way). The folder is written out,
// then the report is rendered from it and it is merged into a second folder.
#include <filesystem>

#include "FuzzSupport.hpp"
#include "loopscope/core/report/StudyReport.hpp"
#include "loopscope/core/study/StudyRunner.hpp"

namespace {
// What a results folder holds (docs/study.md, "Outputs"); parts/ and cells/ by one example each.
const char* const kFiles[] = {"study.json",
                              "summary.json",
                              "run.json",
                              "features.csv",
                              "pipeline.csv",
                              "repeatability.csv",
                              "parts/lc-0000-lc000.json",
                              "parts/submap-0000-lc000_target.json",
                              "parts/submap-0001-lc000_source.json",
                              "cells/lc000.csv",
                              "topdown/lc000.csv",
                              "shards/plan.json"};
constexpr std::size_t kFileCount = sizeof(kFiles) / sizeof(kFiles[0]);
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  namespace fs = std::filesystem;
  const std::string dir = loopscope::fuzz::scratchPath("results"), merged = loopscope::fuzz::scratchPath("merged");
  std::error_code ec;
  fs::remove_all(dir, ec);
  fs::remove_all(merged, ec);
  for (const char* sub : {"/parts", "/cells", "/topdown", "/shards"}) fs::create_directories(dir + sub);
  for (std::size_t at = 0; at + 4 <= size;) {
    const char* name = kFiles[data[at] % kFileCount];
    const std::size_t claimed = data[at + 1] | (std::size_t(data[at + 2]) << 8) | (std::size_t(data[at + 3]) << 16);
    const std::size_t length = std::min(claimed, size - at - 4);
    loopscope::fuzz::writeScratch(dir + "/" + name, data + at + 4, length);
    at += 4 + length;
  }
  (void)loopscope::core::report::renderStudyReport(dir);
  (void)loopscope::core::study::mergeStudies({dir}, merged);
  return 0;
}
