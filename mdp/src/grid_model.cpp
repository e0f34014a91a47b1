#include "twtlkit/mdp/grid_model.hpp"

#include <stdexcept>
#include <string>

namespace twtlkit::mdp {
namespace {

bool is_bridge(CellKind k) {
  return k == CellKind::BridgeNorth || k == CellKind::BridgeSouth || k == CellKind::BridgeEast ||
         k == CellKind::BridgeWest;
}

Move bridge_direction(CellKind k) {
  switch (k) {
    case CellKind::BridgeNorth: return Move::N;
    case CellKind::BridgeSouth: return Move::S;
    case CellKind::BridgeEast: return Move::E;
    default: return Move::W;
  }
}

Cell step(Cell c, Move m) {
  const auto d = offset(m);
  return Cell{c.row + d[0], c.col + d[1]};
}

// The two directions 45° to either side of a (non-Stay) move: the neighbours in the cyclic order
// N NE E SE S SW W NW.
std::array<Move, 2> side_moves(Move m) {
  const auto i = static_cast<std::uint8_t>(m);
  return {static_cast<Move>((i + 7) % 8), static_cast<Move>((i + 1) % 8)};
}

}  // namespace

bool move_allowed(const GridMap& map, Cell from, Move m, Mobility mobility) {
  if (!cell_allowed(map, from, mobility)) return false;
  if (m == Move::Stay) return true;
  const Cell to = step(from, m);
  if (!cell_allowed(map, to, mobility)) return false;
  if (mobility == Mobility::Ground) {
    // One-way bridges: entered and left only by the move in the bridge's own direction.
    const CellKind kf = map.kind(from), kt = map.kind(to);
    if (is_bridge(kf) && m != bridge_direction(kf)) return false;
    if (is_bridge(kt) && m != bridge_direction(kt)) return false;
  }
  return true;
}

GridModel build_grid_model(const Scenario& scenario, std::size_t type_index) {
  if (type_index >= scenario.robot_types.size())
    throw std::invalid_argument("build_grid_model: robot type index " + std::to_string(type_index) +
                                " out of range");
  const RobotType& type = scenario.robot_types[type_index];
  const GridMap& map = scenario.map;
  const auto props = proposition_names(scenario);

  std::vector<std::string> action_names(kMoveNames.begin(), kMoveNames.end());
  MdpBuilder builder(action_names, props, type.epsilon_estimate);

  std::vector<MdpState> state_of(map.kinds.size(), MdpState::invalid());
  std::vector<Cell> cell_of;
  // Per-cell labels: proposition regions covering the cell.
  std::vector<std::vector<PropositionIndex>> labels(map.kinds.size());
  for (const auto& region : scenario.regions) {
    if (!region.proposition) continue;
    const auto bit = logic::proposition_bit(props, region.name);
    for (const Cell c : region.cells)
      if (map.in_bounds(c)) labels[map.index(c)].push_back(static_cast<PropositionIndex>(*bit));
  }
  for (std::int32_t r = 0; r < static_cast<std::int32_t>(map.rows); ++r)
    for (std::int32_t c = 0; c < static_cast<std::int32_t>(map.cols); ++c) {
      const Cell cell{r, c};
      if (!cell_allowed(map, cell, type.mobility)) continue;
      state_of[map.index(cell)] = builder.add_state(labels[map.index(cell)], to_string(cell));
      cell_of.push_back(cell);
    }

  const double eps = type.epsilon;
  const double threshold = 1.0 - type.epsilon_estimate;
  std::vector<double> probabilities;  // in the order the builder will lay out transitions
  struct Row {
    std::vector<MdpState> support;
    std::vector<double> prob;
  };
  std::vector<std::vector<Row>> rows(cell_of.size());
  for (std::size_t si = 0; si < cell_of.size(); ++si) {
    const Cell cell = cell_of[si];
    const MdpState s(static_cast<std::uint32_t>(si));
    const double reward = cell_reward(scenario, type, cell);
    for (std::size_t mi = 0; mi < kNumMoves; ++mi) {
      const Move m = static_cast<Move>(mi);
      if (!move_allowed(map, cell, m, type.mobility)) continue;
      Row row;
      if (m == Move::Stay || eps == 0.0) {
        row.support = {state_of[map.index(step(cell, m))]};
        row.prob = {1.0};
      } else {
        std::vector<MdpState> slips;
        for (Move side : side_moves(m))
          if (move_allowed(map, cell, side, type.mobility)) slips.push_back(state_of[map.index(step(cell, side))]);
        slips.push_back(s);  // staying in place is always a possible slip outcome
        row.support.push_back(state_of[map.index(step(cell, m))]);
        row.prob.push_back(1.0 - eps);
        for (MdpState t : slips) {
          row.support.push_back(t);
          row.prob.push_back(eps / static_cast<double>(slips.size()));
        }
      }
      std::vector<MdpState> intended;
      std::vector<MdpState> support_sorted;  // intended first, as the builder stores them
      std::vector<double> prob_sorted;
      for (std::size_t k = 0; k < row.support.size(); ++k)
        if (row.prob[k] >= threshold) {
          intended.push_back(row.support[k]);
          support_sorted.push_back(row.support[k]);
          prob_sorted.push_back(row.prob[k]);
        }
      for (std::size_t k = 0; k < row.support.size(); ++k)
        if (row.prob[k] < threshold) {
          support_sorted.push_back(row.support[k]);
          prob_sorted.push_back(row.prob[k]);
        }
      builder.add_choice(s, to_action(m), reward, support_sorted, intended);
      rows[si].push_back(Row{std::move(support_sorted), std::move(prob_sorted)});
    }
  }
  LabeledMdp mdp = std::move(builder).build();
  // Choices were added per state in increasing action order and the builder keeps that order and
  // the support order (intended first), so the rows line up with the CSR transitions.
  probabilities.reserve(mdp.num_transitions());
  for (const auto& per_state : rows)
    for (const auto& row : per_state) probabilities.insert(probabilities.end(), row.prob.begin(), row.prob.end());
  TrueDynamics truth(mdp, std::move(probabilities));
  return GridModel{std::move(mdp), std::move(truth), map, type.mobility, std::move(cell_of), std::move(state_of)};
}

}  // namespace twtlkit::mdp
