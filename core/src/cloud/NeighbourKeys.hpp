#pragma once
// Private to core: neighbour lists sorted as FLANN sorts them (its DistanceIndex: ascending squared
// distance, equal distances by tree index), with one integer comparison per step. A squared
// distance is never negative, so its float bits order as unsigned integers; a 64-bit key of those
// bits over the tree index orders exactly as the (distance, index) pair. Sorting pairs with a
// two-field comparison was a third of SIFT3D's time and half of the SHOT reference frames'.
#include <algorithm>
#include <cstdint>
#include <cstring>
#include <vector>

namespace loopscope::core {

inline std::uint64_t neighbourKey(float sqrDistance, std::uint32_t treeIndex) {
  std::uint32_t bits;
  std::memcpy(&bits, &sqrDistance, sizeof bits);
  return (std::uint64_t{bits} << 32) | treeIndex;
}

inline float keyDistance(std::uint64_t key) {
  const auto bits = static_cast<std::uint32_t>(key >> 32);
  float d;
  std::memcpy(&d, &bits, sizeof d);
  return d;
}

inline std::uint32_t keyIndex(std::uint64_t key) {
  return static_cast<std::uint32_t>(key);
}

/// The first `keep` keys in order (all when `keep` is 0 or not smaller than their number).
inline void sortNeighbourKeys(std::vector<std::uint64_t>& keys, std::size_t keep = 0) {
  if (keep > 0 && keys.size() > keep) {
    std::nth_element(keys.begin(), keys.begin() + static_cast<std::ptrdiff_t>(keep), keys.end());
    keys.resize(keep);
  }
  std::sort(keys.begin(), keys.end());
}

/// Sorted `keys` as neighbours: their distances and, through `original`, cloud indices.
template <class Index>
int keysOut(const std::vector<std::uint64_t>& keys, const std::vector<Index>& original, std::vector<Index>& k_indices,
            std::vector<float>& k_sqr_distances) {
  k_indices.resize(keys.size());
  k_sqr_distances.resize(keys.size());
  for (std::size_t i = 0; i < keys.size(); ++i) {
    k_sqr_distances[i] = keyDistance(keys[i]);
    k_indices[i] = original[keyIndex(keys[i])];
  }
  return static_cast<int>(keys.size());
}

}  // namespace loopscope::core
