#pragma once
// LargeAllocator: the allocator of the big CSR arrays of products. Blocks of at least 2 MiB are
// 2 MiB-aligned and advised for transparent huge pages (madvise MADV_HUGEPAGE), because on the
// virtual machines this runs on, first-touch page faults (one per 4 KiB page) dominate the time
// to build a product of millions of states; huge pages cut their number by 512. Smaller blocks
// use operator new. Stateless; all instances compare equal.

#include <cstddef>
#include <new>

namespace twtlkit::mdp::detail {

[[nodiscard]] void* allocate_large(std::size_t bytes);
void deallocate_large(void* p, std::size_t bytes) noexcept;

template <class T>
struct LargeAllocator {
  using value_type = T;
  LargeAllocator() = default;
  template <class U>
  constexpr LargeAllocator(const LargeAllocator<U>&) noexcept {}  // NOLINT: allocator rebinding
  [[nodiscard]] T* allocate(std::size_t n) {
    if (n > static_cast<std::size_t>(-1) / sizeof(T)) throw std::bad_array_new_length();
    return static_cast<T*>(allocate_large(n * sizeof(T)));
  }
  void deallocate(T* p, std::size_t n) noexcept { deallocate_large(p, n * sizeof(T)); }
  template <class U>
  friend constexpr bool operator==(const LargeAllocator&, const LargeAllocator<U>&) noexcept {
    return true;
  }
};

}  // namespace twtlkit::mdp::detail
