#pragma once
// Transitions of a Dfa grouped per (from, to) pair, for the exports. Internal.

#include <algorithm>
#include <cstdint>
#include <vector>

#include "twtlkit/automata/dfa.hpp"

namespace twtlkit::automata::detail {

struct EdgeGroup {
  std::uint32_t from = 0, to = 0;
  std::vector<Letter> letters;  ///< increasing
};

/// Sorted by (from, to). O(states · 2^|AP| · log).
inline std::vector<EdgeGroup> edge_groups(const Dfa& dfa) {
  std::vector<EdgeGroup> out;
  std::vector<std::pair<std::uint32_t, Letter>> row;
  for (std::uint32_t q = 0; q < dfa.num_states(); ++q) {
    row.clear();
    for (Letter l = 0; l < dfa.num_letters(); ++l)
      if (const DfaState r = dfa.next(DfaState(q), l); r.valid()) row.emplace_back(r.value(), l);
    std::sort(row.begin(), row.end());
    for (const auto& [to, l] : row) {
      if (out.empty() || out.back().from != q || out.back().to != to) out.push_back({q, to, {}});
      out.back().letters.push_back(l);
    }
  }
  return out;
}

}  // namespace twtlkit::automata::detail
