#pragma once
// Private to core: neighbour lists sorted as FLANN sorts them (its DistanceIndex: ascending squared
// distance, equal distances by tree index), with one integer comparison per step. A squared
// distance is never negative, so its float bits order as unsigned integers; a 64-bit key of those
// bits over the tree index orders exactly as the (distance, index) pair. Sorting pairs with a
// two-field comparison was a third of SIFT3D's time and half of the SHOT reference frames'.
#include <algorithm>
#include <cmath>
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

/// From this many keys the bucket sort beats std::sort (measured on SIFT3D's and the shared
/// lists' searches).
constexpr std::size_t kBucketSortFrom = 32;

/// Sorts `keys` whose distances all lie in [0, bound): distributed into as many buckets as keys
/// by distance / bound (a monotone map, so bucket order is key order), each bucket then sorted on
/// its own. Around a point of a surface the neighbours' squared distances spread about evenly
/// over [0, r^2) (the count within d grows as d^2), so buckets hold one or two keys and the sort
/// is linear; an uneven spread only makes the buckets larger (each falls back to std::sort).
inline void bucketSortNeighbourKeys(std::vector<std::uint64_t>& keys, float bound) {
  const std::size_t n = keys.size();
  thread_local std::vector<std::uint32_t> start;
  thread_local std::vector<std::uint64_t> out;
  start.assign(n + 1, 0);
  out.resize(n);
  const float scale = static_cast<float>(n) / bound;
  auto bucket = [&](std::uint64_t k) { return std::min(n - 1, static_cast<std::size_t>(keyDistance(k) * scale)); };
  for (std::uint64_t k : keys) ++start[bucket(k) + 1];
  for (std::size_t b = 0; b < n; ++b) start[b + 1] += start[b];
  for (std::uint64_t k : keys) out[start[bucket(k)]++] = k;  // start[b] is now bucket b's end
  std::size_t begin = 0;
  for (std::size_t b = 0; b < n; ++b) {
    const std::size_t end = start[b];
    if (end - begin > 1)
      std::sort(out.begin() + static_cast<std::ptrdiff_t>(begin), out.begin() + static_cast<std::ptrdiff_t>(end));
    begin = end;
  }
  keys.swap(out);
}

/// The first `keep` keys in order (all when `keep` is 0 or not smaller than their number).
/// `bound`, when positive: every key's distance is below it (a radius search's bound).
inline void sortNeighbourKeys(std::vector<std::uint64_t>& keys, std::size_t keep = 0, float bound = 0.f) {
  if (keep > 0 && keys.size() > keep) {
    std::nth_element(keys.begin(), keys.begin() + static_cast<std::ptrdiff_t>(keep), keys.end());
    keys.resize(keep);
  } else if (bound > 0.f && keys.size() >= kBucketSortFrom && std::isfinite(static_cast<float>(keys.size()) / bound)) {
    bucketSortNeighbourKeys(keys, bound);
    return;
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
