#pragma once
// InternTable: hash-consing of variable-length keys of 32-bit words to dense ids 0, 1, 2, …
// Keys are stored back to back in one arena, the hash index is open addressing over ids, so a
// table of n keys of total length m costs about 4·m + 40·n bytes. intern() and get() are O(key
// length) expected. Internal to the automata module (monitor states of TWTL subformulas).

#include <cstdint>
#include <span>
#include <utility>
#include <vector>

namespace twtlkit::automata::detail {

class InternTable {
 public:
  InternTable() { slots_.assign(16, kEmpty); }

  /// The id of `key`, inserting it if new; `.second` is true when it was inserted.
  std::pair<std::uint32_t, bool> intern(std::span<const std::uint32_t> key) {
    if ((size() + 1) * 2 > slots_.size()) grow();
    const std::uint64_t h = hash(key);
    const auto tag = static_cast<std::uint32_t>(h >> 32);
    const std::size_t mask = slots_.size() - 1;
    for (std::size_t i = h & mask;; i = (i + 1) & mask) {
      const std::uint64_t slot = slots_[i];
      if (slot == kEmpty) {
        const auto new_id = static_cast<std::uint32_t>(size());
        data_.insert(data_.end(), key.begin(), key.end());
        start_.push_back(data_.size());
        hashes_.push_back(h);
        slots_[i] = (std::uint64_t{tag} << 32) | new_id;
        return {new_id, true};
      }
      // The slot keeps the upper hash bits next to the id, so a probe rarely touches the keys.
      const auto id = static_cast<std::uint32_t>(slot);
      if (static_cast<std::uint32_t>(slot >> 32) == tag && equal(get(id), key)) return {id, false};
    }
  }

  [[nodiscard]] std::span<const std::uint32_t> get(std::uint32_t id) const {
    return {data_.data() + start_[id], data_.data() + start_[id + 1]};
  }
  [[nodiscard]] std::size_t size() const { return start_.size() - 1; }
  [[nodiscard]] std::size_t memory_bytes() const {
    return data_.capacity() * 4 + start_.capacity() * 8 + hashes_.capacity() * 8 +
           slots_.capacity() * 8;
  }

 private:
  static constexpr std::uint64_t kEmpty = ~std::uint64_t{0};

  static std::uint64_t hash(std::span<const std::uint32_t> key) {
    std::uint64_t h = 0x243F6A8885A308D3ull ^ key.size();
    for (const std::uint32_t x : key) h = (h ^ x) * 0x9E3779B97F4A7C15ull;
    // splitmix64 finalizer: the probe index uses the low bits, so mix the high ones down.
    h ^= h >> 30;
    h *= 0xBF58476D1CE4E5B9ull;
    h ^= h >> 27;
    h *= 0x94D049BB133111EBull;
    return h ^ (h >> 31);
  }
  static bool equal(std::span<const std::uint32_t> a, std::span<const std::uint32_t> b) {
    if (a.size() != b.size()) return false;
    for (std::size_t i = 0; i < a.size(); ++i)
      if (a[i] != b[i]) return false;
    return true;
  }
  void grow() {
    std::vector<std::uint64_t> slots(slots_.size() * 2, kEmpty);
    const std::size_t mask = slots.size() - 1;
    for (std::uint32_t id = 0; id < size(); ++id) {
      std::size_t i = hashes_[id] & mask;
      while (slots[i] != kEmpty) i = (i + 1) & mask;
      slots[i] = ((hashes_[id] >> 32) << 32) | id;
    }
    slots_ = std::move(slots);
  }

  std::vector<std::uint32_t> data_;
  std::vector<std::size_t> start_{0};
  std::vector<std::uint64_t> hashes_;
  std::vector<std::uint64_t> slots_;  ///< (upper 32 hash bits << 32) | id, or kEmpty
};

}  // namespace twtlkit::automata::detail
