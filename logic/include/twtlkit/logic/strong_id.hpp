#pragma once
// StrongId<Tag>: an integer index that cannot be mixed with another kind of index.
// Used for DFA states, MDP states, product states, actions, robots and tasks, so that
// passing a DFA state where an MDP state is expected is a compile error. O(1) everything.

#include <compare>
#include <cstdint>
#include <functional>
#include <limits>

namespace twtlkit::logic {

template <class Tag, class Rep = std::uint32_t>
class StrongId {
 public:
  using rep_type = Rep;
  constexpr StrongId() = default;
  constexpr explicit StrongId(Rep value) : value_(value) {}
  [[nodiscard]] constexpr Rep value() const { return value_; }
  /// The index as a size_t, for subscripting dense arrays.
  [[nodiscard]] constexpr std::size_t index() const { return static_cast<std::size_t>(value_); }
  [[nodiscard]] static constexpr StrongId invalid() { return StrongId(std::numeric_limits<Rep>::max()); }
  [[nodiscard]] constexpr bool valid() const { return value_ != std::numeric_limits<Rep>::max(); }
  friend constexpr auto operator<=>(StrongId, StrongId) = default;

 private:
  Rep value_ = std::numeric_limits<Rep>::max();
};

}  // namespace twtlkit::logic

template <class Tag, class Rep>
struct std::hash<twtlkit::logic::StrongId<Tag, Rep>> {
  std::size_t operator()(twtlkit::logic::StrongId<Tag, Rep> id) const noexcept {
    return std::hash<Rep>{}(id.value());
  }
};
