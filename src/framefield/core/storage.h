#pragma once
/// \file storage.h
/// Allocating large buffers without a page-fault storm.

#include <cstddef>
#include <vector>

namespace framefield {

/// Advises the kernel to back [data, data + bytes) with transparent huge pages
/// (a hint; a no-op on small ranges and on systems without it). Where page faults
/// are expensive (virtual machines), faulting in tens of megabytes 4 KiB at a time
/// costs several times the work done on them; with 2 MiB pages little more than
/// writing the memory.
void advise_huge_pages(void* data, std::size_t bytes);

/// Makes room for n elements in `v`; when it has to grow, its contents are dropped
/// first (no peak of old + new) and the new block is advised to use huge pages
/// before anything touches it.
template <class T>
void reserve_storage(std::vector<T>& v, std::size_t n) {
  if (v.capacity() >= n) return;
  std::vector<T>().swap(v);
  v.reserve(n);
  advise_huge_pages(v.data(), n * sizeof(T));
}

}  // namespace framefield
