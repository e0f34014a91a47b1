#pragma once
// Distance-to-F⊗ over ε-stochastic transitions (paper Def. 4.3–4.4, eq. 7): D(p) is the least number
// of intended transitions (those the robot knows have probability ≥ 1 − ε_i, Assumption 1) from p to
// an accepting product state; kInfiniteDistance when no such path exists (e.g. the rejected state).
// Computed by one breadth-first search backwards from F⊗ over the reversed intended edges:
// O(states + intended transitions) time and memory.

#include <cstdint>
#include <limits>
#include <vector>

#include "twtlkit/mdp/product.hpp"

namespace twtlkit::mdp {

inline constexpr std::uint32_t kInfiniteDistance = std::numeric_limits<std::uint32_t>::max();

/// D^ε(p) for every product state p (indexed by ProductState::index()); 0 on F⊗.
[[nodiscard]] std::vector<std::uint32_t> distance_to_accepting(const ProductMdp& product);

}  // namespace twtlkit::mdp
