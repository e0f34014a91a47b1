#include "twtlkit/mdp/detail/large_allocator.hpp"

#include <sys/mman.h>

#include <cstdlib>

namespace twtlkit::mdp::detail {
namespace {
constexpr std::size_t kHuge = std::size_t{2} << 20;  // 2 MiB, the x86-64 huge page size
}

void* allocate_large(std::size_t bytes) {
  if (bytes < kHuge) return ::operator new(bytes);
  const std::size_t rounded = (bytes + kHuge - 1) / kHuge * kHuge;
  void* p = std::aligned_alloc(kHuge, rounded);
  if (p == nullptr) throw std::bad_alloc();
  // Advisory only: without transparent huge pages this fails harmlessly.
  (void)::madvise(p, rounded, MADV_HUGEPAGE);
  return p;
}

void deallocate_large(void* p, std::size_t bytes) noexcept {
  if (bytes < kHuge) ::operator delete(p, bytes);
  else std::free(p);
}

}  // namespace twtlkit::mdp::detail
