#include "framefield/core/storage.h"

#include <cstdint>
#include <limits>

#if defined(__linux__)
#include <sys/mman.h>
#endif

namespace framefield {

std::optional<std::size_t> checked_product(std::initializer_list<std::int64_t> factors) {
  constexpr std::uint64_t kMax =
      static_cast<std::uint64_t>(std::numeric_limits<std::ptrdiff_t>::max());
  std::uint64_t product = 1;
  for (const std::int64_t f : factors) {
    if (f < 0) return std::nullopt;
    if (__builtin_mul_overflow(product, static_cast<std::uint64_t>(f), &product))
      return std::nullopt;
  }
  if (product > kMax) return std::nullopt;
  return static_cast<std::size_t>(product);
}

void advise_huge_pages(void* data, std::size_t bytes) {
#if defined(__linux__) && defined(MADV_HUGEPAGE)
  constexpr std::uintptr_t kHuge = std::uintptr_t{1} << 21;
  if (bytes < 4 * kHuge) return;
  const auto begin = reinterpret_cast<std::uintptr_t>(data);
  const std::uintptr_t lo = (begin + kHuge - 1) & ~(kHuge - 1);
  const std::uintptr_t hi = (begin + bytes) & ~(kHuge - 1);
  if (hi > lo) madvise(reinterpret_cast<void*>(lo), hi - lo, MADV_HUGEPAGE);
#else
  (void)data;
  (void)bytes;
#endif
}

}  // namespace framefield
