#pragma once
// CountingIterator: an input iterator over a text that publishes how far it has been read, so a
// streaming parser that does not report positions itself (nlohmann::json's SAX callbacks for '['
// and '{') can still locate a diagnostic. Used by the JSON readers of verify and alloc. O(1) per
// character.

#include <cstddef>
#include <iterator>

namespace twtlkit::logic {

struct CountingIterator {
  using iterator_category = std::input_iterator_tag;
  using value_type = char;
  using difference_type = std::ptrdiff_t;
  using pointer = const char*;
  using reference = const char&;
  const char* p = nullptr;
  const char* begin = nullptr;
  std::size_t* position = nullptr;  ///< set to the characters consumed so far (may be null)
  reference operator*() const { return *p; }
  CountingIterator& operator++() {
    ++p;
    if (position) *position = static_cast<std::size_t>(p - begin);
    return *this;
  }
  CountingIterator operator++(int) {
    CountingIterator old = *this;
    ++*this;
    return old;
  }
  friend bool operator==(const CountingIterator& a, const CountingIterator& b) { return a.p == b.p; }
  friend bool operator!=(const CountingIterator& a, const CountingIterator& b) { return a.p != b.p; }
};

}  // namespace twtlkit::logic
