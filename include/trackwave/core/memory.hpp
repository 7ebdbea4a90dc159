// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// Large buffers: fault them in at once instead of page by page.
#include <cstddef>
#include <vector>

namespace trackwave {

/// Asks the kernel to back the whole pages of [data, data + bytes) with transparent huge pages
/// and to fault them in now, writable: one system call instead of one page fault per 4 KiB,
/// which on a virtual machine costs more than the work that fills the buffer
/// (docs/performance.md). Advisory: below 2 MiB, or where the kernel refuses, nothing changes.
void PrefaultForWriting(void* data, std::size_t bytes);

/// v.reserve(n), prefaulted when it is large.
template <typename T>
void ReservePrefaulted(std::vector<T>& v, std::size_t n) {
  v.reserve(n);
  PrefaultForWriting(v.data(), n * sizeof(T));
}

}  // namespace trackwave
