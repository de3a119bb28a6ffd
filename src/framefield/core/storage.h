#pragma once
/// \file storage.h
/// Sizes of large buffers, checked; allocating them without a page-fault storm.

#include <cstddef>
#include <cstdint>
#include <initializer_list>
#include <optional>
#include <vector>

namespace framefield {

/// The product of `factors` (element counts, bytes per element, ...) as a size, or
/// nothing if a factor is negative or the product exceeds PTRDIFF_MAX (the most a
/// std::vector or a pointer difference can hold). Every size computed from numbers
/// read from a file goes through here: a plain product wraps around 2^64 and turns a
/// hostile header into a small buffer that later code reads far beyond.
std::optional<std::size_t> checked_product(std::initializer_list<std::int64_t> factors);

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
