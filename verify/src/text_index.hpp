#pragma once
// Private: TextIndex, texts → 32-bit ids for the model readers (the state names and the number
// texts of a file, looked up two to four times per transition). Keys are views into the text
// being read, which outlives the index. Open addressing with linear probing; each slot keeps the
// upper hash bits beside the id, so a probe rarely compares a key. The hash reads a short text
// as one or two 64-bit words (names and probabilities are mostly ≤ 16 bytes), which is what
// made it cheaper than std::hash + std::unordered_map here (issue 13 §4: those were a quarter of
// reading a 48 MB model). O(key length) expected per lookup; 12 bytes per slot, at most half full, plus 24 per key.

#include <cstdint>
#include <cstring>
#include <optional>
#include <string_view>
#include <vector>

namespace twtlkit::verify::detail {

/// Equality of two short texts as a size test and one inlined memcmp (operator== on string_view
/// was an out-of-line call per key of a million transitions).
inline bool same_text(std::string_view a, std::string_view b) {
  if (a.size() != b.size()) return false;
  if (a.size() > 16) return std::memcmp(a.data(), b.data(), a.size()) == 0;
  for (std::size_t i = 0; i < a.size(); ++i)  // short: a call to memcmp would cost more
    if (a[i] != b[i]) return false;
  return true;
}

class TextIndex {
 public:
  TextIndex() { slots_.assign(16, Slot{}); }

  /// The id stored for `key`, if any.
  [[nodiscard]] std::optional<std::uint32_t> find(std::string_view key) const {
    const std::uint64_t h = hash(key);
    const std::size_t mask = slots_.size() - 1;
    for (std::size_t i = h & mask;; i = (i + 1) & mask) {
      const Slot& s = slots_[i];
      if (s.tag == kEmpty) return std::nullopt;
      if (s.tag == tag_of(h) && same_text(keys_[s.id_slot], key)) return s.id;
    }
  }

  /// Stores `id` for `key`; false (and nothing changed) if `key` is already there.
  bool insert(std::string_view key, std::uint32_t id) {
    if ((keys_.size() + 1) * 2 > slots_.size()) grow();
    const std::uint64_t h = hash(key);
    const std::size_t mask = slots_.size() - 1;
    for (std::size_t i = h & mask;; i = (i + 1) & mask) {
      Slot& s = slots_[i];
      if (s.tag == kEmpty) {
        s = Slot{tag_of(h), static_cast<std::uint32_t>(keys_.size()), id};
        keys_.push_back(key);
        hashes_.push_back(h);
        return true;
      }
      if (s.tag == tag_of(h) && same_text(keys_[s.id_slot], key)) return false;
    }
  }

  [[nodiscard]] std::size_t size() const { return keys_.size(); }
  void reserve(std::size_t n) {
    keys_.reserve(n);
    hashes_.reserve(n);
    while (slots_.size() < 2 * n) grow();
  }

 private:
  // tag 0 marks an empty slot; real tags are forced odd.
  static constexpr std::uint32_t kEmpty = 0;
  struct Slot {
    std::uint32_t tag = kEmpty;
    std::uint32_t id_slot = 0;  ///< index into keys_/hashes_
    std::uint32_t id = 0;       ///< the stored id
  };
  static std::uint32_t tag_of(std::uint64_t h) { return static_cast<std::uint32_t>(h >> 32) | 1u; }
  static std::uint64_t word(const char* p, std::size_t n) {  // n ≤ 8 bytes, little-endian
    std::uint64_t w = 0;
    if (n == 8) {
      std::memcpy(&w, p, 8);  // a constant size: one load
      return w;
    }
    for (std::size_t i = 0; i < n; ++i) w |= std::uint64_t{static_cast<unsigned char>(p[i])} << (8 * i);
    return w;
  }
  static std::uint64_t hash(std::string_view key) {
    const char* p = key.data();
    const std::size_t n = key.size();
    std::uint64_t h = 0x243F6A8885A308D3ull ^ n;
    if (n <= 8) {
      h = (h ^ word(p, n)) * 0x9E3779B97F4A7C15ull;
    } else if (n <= 16) {  // the first and the last 8 bytes (overlapping when n < 16)
      h = (h ^ word(p, 8)) * 0x9E3779B97F4A7C15ull;
      h = (h ^ word(p + n - 8, 8)) * 0x9E3779B97F4A7C15ull;
    } else {
      std::size_t i = 0;
      for (; i + 8 <= n; i += 8) h = (h ^ word(p + i, 8)) * 0x9E3779B97F4A7C15ull;
      h = (h ^ word(p + i, n - i)) * 0x9E3779B97F4A7C15ull;
    }
    // splitmix64 finalizer: the probe index uses the low bits, so mix the high ones down.
    h ^= h >> 30;
    h *= 0xBF58476D1CE4E5B9ull;
    h ^= h >> 27;
    h *= 0x94D049BB133111EBull;
    return h ^ (h >> 31);
  }
  void grow() {
    std::vector<Slot> slots(slots_.size() * 2);
    const std::size_t mask = slots.size() - 1;
    for (const Slot& s : slots_) {
      if (s.tag == kEmpty) continue;
      std::size_t i = hashes_[s.id_slot] & mask;
      while (slots[i].tag != kEmpty) i = (i + 1) & mask;
      slots[i] = s;
    }
    slots_ = std::move(slots);
  }

  std::vector<std::string_view> keys_;
  std::vector<std::uint64_t> hashes_;
  std::vector<Slot> slots_;
};

}  // namespace twtlkit::verify::detail
