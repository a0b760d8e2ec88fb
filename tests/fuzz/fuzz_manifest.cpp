// manifest.json text through the manifest parser; a manifest that parses serialises and
// parses again to the same loop closures and submaps.
#include "FuzzSupport.hpp"
#include "loopscope/core/dataset/Dataset.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  auto m = loopscope::core::parseManifest(loopscope::fuzz::text(data, size), "fuzz/manifest.json");
  if (!m) return 0;
  auto again = loopscope::core::parseManifest(loopscope::core::serializeManifest(*m), "fuzz/round-trip");
  if (!again || again->submaps.size() != m->submaps.size() || again->loopClosures.size() != m->loopClosures.size())
    std::abort();
  return 0;
}
