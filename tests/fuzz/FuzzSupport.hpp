#pragma once
// Shared by the fuzz targets (docs/reliability.md): each target defines LLVMFuzzerTestOneInput;
// built with clang's libFuzzer it is fuzzed, built with replay_main.cpp it replays a corpus
// (seeds and every input that once crashed) as an ordinary test.
#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>

namespace loopscope::fuzz {

/// A file path in a private temporary folder, the same for the whole process (the parsers of
/// cloud and raw survey files read paths, not buffers).
inline std::string scratchPath(const std::string& name) {
  static const std::string dir = [] {
    char tmpl[] = "/tmp/loopscope-fuzz-XXXXXX";
    const char* made = mkdtemp(tmpl);
    if (!made) std::abort();
    static const std::string kept(made);
    std::atexit([] { std::filesystem::remove_all(kept); });
    return kept;
  }();
  return dir + "/" + name;
}

/// Writes `data` to `path` (replacing it); aborts if the scratch folder is unusable, which
/// is a broken fuzzing set-up, not a finding.
inline void writeScratch(const std::string& path, const std::uint8_t* data, std::size_t size) {
  FILE* f = std::fopen(path.c_str(), "wb");
  if (!f) std::abort();
  if (size && std::fwrite(data, 1, size, f) != size) std::abort();
  std::fclose(f);
}

inline std::string text(const std::uint8_t* data, std::size_t size) {
  return std::string(reinterpret_cast<const char*>(data), size);
}

}  // namespace loopscope::fuzz
