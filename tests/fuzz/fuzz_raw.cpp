// Raw survey files (docs/raw-format.md): the first byte picks survey.json, the navigation log,
// the camera frame list, the loop events or the laser log; the rest is the file.
#include <filesystem>

#include "FuzzSupport.hpp"
#include "loopscope/core/raw/LaserLog.hpp"
#include "loopscope/core/raw/RawSurveyIO.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 1) return 0;
  namespace raw = loopscope::core::raw;
  const std::string dir = loopscope::fuzz::scratchPath("raw");
  for (const char* sub : {"/laser", "/camera", "/navigation"}) std::filesystem::create_directories(dir + sub);
  const std::uint8_t which = data[0] % 5;
  static const char* kFile[] = {raw::RawPaths::kSurvey, raw::RawPaths::kNavigation, raw::RawPaths::kFrames,
                                raw::RawPaths::kEvents, raw::RawPaths::kLaser};
  const std::string path = dir + "/" + kFile[which];
  loopscope::fuzz::writeScratch(path, data + 1, size - 1);
  switch (which) {
    case 0:
      (void)raw::readSurveyMeta(dir);
      break;
    case 1:
      (void)raw::readNavigation(path);
      break;
    case 2:
      (void)raw::readFrames(path);
      break;
    case 3:
      (void)raw::readEvents(path);
      break;
    default: {
      raw::LaserLogReader log;
      if (log.open(path)) {
        for (std::size_t i = 0; i < log.lineCount() && i < 64; ++i) (void)log.read(i);
        (void)log.linesBetween(0.0, 1e9);
      }
    }
  }
  return 0;
}
