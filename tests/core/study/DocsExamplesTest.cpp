// Issue 21: the docs' JSON examples are valid input — each ```json block of docs/*.md is read by
// the reader of what it shows (a study config, a manifest, loop events); a fragment of a larger
// file must at least be JSON once wrapped in braces.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "loopscope/core/base/AtomicFile.hpp"
#include "loopscope/core/dataset/Dataset.hpp"
#include "loopscope/core/raw/RawSurveyIO.hpp"
#include "loopscope/core/study/StudyConfig.hpp"
#include "support/TempDir.hpp"

namespace fs = std::filesystem;
using namespace loopscope::core;

namespace {

struct Block {
  std::string file;
  int line = 0;
  std::string text;
};

std::vector<Block> jsonBlocks() {
  std::vector<Block> out;
  for (const auto& e : fs::directory_iterator(fs::path(LOOPSCOPE_SOURCE_DIR) / "docs")) {
    if (e.path().extension() != ".md") continue;
    std::ifstream in(e.path());
    std::string line;
    int n = 0;
    Block* open = nullptr;
    while (std::getline(in, line)) {
      ++n;
      if (!open && line.rfind("```json", 0) == 0) {
        out.push_back({e.path().filename().string(), n, ""});
        open = &out.back();
      } else if (open && line.rfind("```", 0) == 0) {
        open = nullptr;
      } else if (open) {
        open->text += line + "\n";
      }
    }
  }
  return out;
}

TEST(DocsExamples, EveryJsonBlockIsValidInputForItsReader) {
  const auto blocks = jsonBlocks();
  ASSERT_GE(blocks.size(), 5u) << "the docs' JSON examples were not found";
  loopscope::test::TempDir tmp;
  for (const auto& b : blocks) {
    const std::string where = b.file + ":" + std::to_string(b.line);
    const bool fragment =
        b.text.find_first_not_of(" \n") != std::string::npos && b.text[b.text.find_first_not_of(" \n")] == '"';
    const std::string text = fragment ? "{" + b.text + "}" : b.text;
    const auto j = nlohmann::json::parse(text, nullptr, false, /*ignore_comments=*/true);
    ASSERT_FALSE(j.is_discarded()) << where << " is not JSON:\n" << b.text;
    if (fragment) continue;
    if (j.contains("schema_version")) {
      ASSERT_TRUE(writeFileAtomically(tmp.file("manifest.json"), text).isOk());
      for (const auto& s : j["submaps"]) {  // open checks the files are there, not what they hold
        fs::create_directories((tmp.path() / s["file"].get<std::string>()).parent_path());
        std::ofstream(tmp.path() / s["file"].get<std::string>()) << "";
      }
      auto ds = Dataset::open(tmp.path().string());
      EXPECT_TRUE(ds.isOk()) << where << ": " << ds.status().message();
    } else if (j.contains("loop_events")) {
      ASSERT_TRUE(writeFileAtomically(tmp.file("loop_events.json"), text).isOk());
      auto ev = raw::readEvents(tmp.file("loop_events.json"));
      EXPECT_TRUE(ev.isOk()) << where << ": " << ev.status().message();
    } else {
      auto c = study::StudyConfig::fromJson(text);
      EXPECT_TRUE(c.isOk()) << where << " (read as a study config): " << c.status().message();
    }
  }
}

}  // namespace
