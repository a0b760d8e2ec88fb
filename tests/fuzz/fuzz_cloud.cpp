// Point-cloud files through loadCloud and inspectCloud: the first byte picks the format (PCD,
// PLY or ASCII XYZ), the rest is the file. Our sanity checks run before PCL sees the file.
#include "FuzzSupport.hpp"
#include "loopscope/core/io/CloudIO.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 1) return 0;
  static const char* kExt[] = {".pcd", ".ply", ".xyz"};
  const std::string path = loopscope::fuzz::scratchPath(std::string("cloud") + kExt[data[0] % 3]);
  loopscope::fuzz::writeScratch(path, data + 1, size - 1);
  auto cloud = loopscope::core::loadCloud(path);
  if (cloud) {
    // A cloud that loads is usable: sizes agree and every point is finite.
    const auto& c = *cloud;
    if ((c.hasColor() && c.colors.size() != c.size()) || (c.hasNormals() && c.normals.size() != c.size())) std::abort();
    for (const auto& p : c.points)
      if (!p.allFinite()) std::abort();
  }
  (void)loopscope::core::inspectCloud(path);
  return 0;
}
