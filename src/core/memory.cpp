// SPDX-License-Identifier: GPL-3.0-or-later
#include "trackwave/core/memory.hpp"

#include <cstdint>

#ifdef __linux__
#include <sys/mman.h>
#endif

namespace trackwave {

void PrefaultForWriting(void* data, std::size_t bytes) {
#ifdef __linux__
  constexpr std::uintptr_t kPage = 4096;
  const auto begin = (reinterpret_cast<std::uintptr_t>(data) + kPage - 1) & ~(kPage - 1);
  const auto end = (reinterpret_cast<std::uintptr_t>(data) + bytes) & ~(kPage - 1);
  if (end < begin + (2u << 20)) return;
  void* const start = reinterpret_cast<void*>(begin);
#ifdef MADV_HUGEPAGE
  madvise(start, end - begin, MADV_HUGEPAGE);
#endif
#ifdef MADV_POPULATE_WRITE
  madvise(start, end - begin, MADV_POPULATE_WRITE);  // Linux >= 5.14; EINVAL before: ignored
#endif
#else
  (void)data;
  (void)bytes;
#endif
}

}  // namespace trackwave
