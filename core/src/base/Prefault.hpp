#pragma once
// Private to core: maps the pages of a large, fresh buffer in one system call before threads
// write it.
//
// Why: malloc maps a large buffer anew on each call (a descriptor array of 1000 CSHOT rows is
// 5.4 MB), and the threads that first write it then take one page fault per 4 KiB page, 1,300
// for that array; each fault is a trap into the kernel, and on a virtual machine a costly one.
// MADV_POPULATE_WRITE (Linux 5.14) maps them all at once. Contents are unchanged (a fresh
// anonymous page is zero either way); where the call is unknown it fails and the faults happen
// as before.
#include <cstddef>
#include <cstdint>

#if defined(__linux__)
#include <sys/mman.h>
#include <unistd.h>
#endif

namespace loopscope::core {

inline void prefaultForWriting(void* data, std::size_t bytes) {
#if defined(__linux__) && defined(MADV_POPULATE_WRITE)
  constexpr std::size_t kWorthIt = std::size_t{1} << 20;  // below this, a few faults cost less
  if (bytes < kWorthIt) return;
  const auto page = static_cast<std::uintptr_t>(sysconf(_SC_PAGESIZE));
  const auto first = reinterpret_cast<std::uintptr_t>(data);
  const std::uintptr_t begin = (first + page - 1) & ~(page - 1), end = (first + bytes) & ~(page - 1);
  if (end > begin) (void)madvise(reinterpret_cast<void*>(begin), end - begin, MADV_POPULATE_WRITE);
#else
  (void)data;
  (void)bytes;
#endif
}

}  // namespace loopscope::core
