// Files a user edits by hand: study configs and feature settings (JSON with comments). The
// first byte picks the reader; what parses must serialise to text that parses again.
#include "FuzzSupport.hpp"
#include "loopscope/core/features/FeatureSettings.hpp"
#include "loopscope/core/study/StudyConfig.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 1) return 0;
  const std::string text = loopscope::fuzz::text(data + 1, size - 1);
  if (data[0] % 2 == 0) {
    auto c = loopscope::core::study::StudyConfig::fromJson(text);
    if (c && !loopscope::core::study::StudyConfig::fromJson(c->toJson())) std::abort();
  } else {
    auto s = loopscope::core::FeatureSettings::fromJson(text);
    if (s && !loopscope::core::FeatureSettings::fromJson(s->toJson())) std::abort();
  }
  return 0;
}
