#pragma once
// The grid-world robot model of Example 2.4 / Fig. 3a: one MDP state per cell the robot may occupy
// (row-major order), 9 actions N NE E SE S SW W NW Stay (Action value = Move value).
//  - A move is ENABLED at cell c iff the intended cell is allowed for the robot: in the grid, not
//    restricted, not water for ground robots, and respecting one-way bridges (see CellKind). Diagonal
//    moves are allowed, also between two blocked cells (no corner-cutting rule: the paper has none).
//  - An enabled move reaches its intended cell with probability 1 − ε. With probability ε it slips:
//    to the cell 45° to either side of the intended direction (e.g. N slips to NW or NE, NE to N or
//    E) or stays in place, uniformly among those three outcomes that are allowed (a side direction is
//    allowed iff the move in that direction from c would be enabled; staying always is). Since staying
//    is always allowed there is at least one slip outcome, so no mass is ever lost; ε = 0 gives a
//    deterministic move (the slip outcomes have probability 0 and are not in the support).
//  - Stay is always enabled and deterministic.
//  - Intended successors (Assumption 1): the successors whose true probability is ≥ 1 − ε_i; this
//    always includes the intended cell (1 − ε ≥ 1 − ε_i), and for ε_i < 1/2 only it.
//  - Labels: the proposition regions covering the cell (over proposition_names(scenario), sorted);
//    label-only regions (grey) are not labels.
//  - Rewards: R(s, a) = cell_reward(s) for every enabled a — the reward for BEING in cell s during a
//    step (collected each step spent there, whatever the action). "5 at grey cells" thus pays 5 per
//    step a drone spends on a grey cell.
// Complexity O(cells · 9 · 3).

#include <array>
#include <cstdint>
#include <optional>
#include <string_view>
#include <vector>

#include "twtlkit/mdp/labeled_mdp.hpp"
#include "twtlkit/mdp/scenario.hpp"

namespace twtlkit::mdp {

enum class Move : std::uint8_t { N, NE, E, SE, S, SW, W, NW, Stay };
inline constexpr std::size_t kNumMoves = 9;
inline constexpr std::array<std::string_view, kNumMoves> kMoveNames = {"N",  "NE", "E", "SE", "S",
                                                                     "SW", "W",  "NW", "Stay"};

/// (d_row, d_col) of a move; N is row − 1.
[[nodiscard]] constexpr std::array<std::int32_t, 2> offset(Move m) {
  constexpr std::array<std::array<std::int32_t, 2>, kNumMoves> table = {
      {{-1, 0}, {-1, 1}, {0, 1}, {1, 1}, {1, 0}, {1, -1}, {0, -1}, {-1, -1}, {0, 0}}};
  return table[static_cast<std::size_t>(m)];
}
[[nodiscard]] constexpr Action to_action(Move m) { return Action(static_cast<std::uint32_t>(m)); }

/// Whether a robot of this mobility may take move m from cell `from` (see the header comment);
/// Stay is allowed from any allowed cell.
[[nodiscard]] bool move_allowed(const GridMap& map, Cell from, Move m, Mobility mobility);

struct GridModel {
  LabeledMdp mdp;
  TrueDynamics truth;             ///< the TRUE probabilities (with the type's ε); simulator only
  GridMap map;                    ///< copy of the scenario's map
  Mobility mobility = Mobility::Ground;
  std::vector<Cell> cell_of;      ///< per MdpState
  std::vector<MdpState> state_of; ///< per cell (row-major); invalid() where not allowed

  [[nodiscard]] MdpState state_at(Cell c) const {
    return map.in_bounds(c) ? state_of[map.index(c)] : MdpState::invalid();
  }
};

/// Builds the grid model for robot type `type` (index into scenario.robot_types).
/// Throws std::invalid_argument for an out-of-range type.
[[nodiscard]] GridModel build_grid_model(const Scenario& scenario, std::size_t type);

}  // namespace twtlkit::mdp
