// The grid robot model of Example 2.4: availability, slip distribution at walls, corners, water
// and bridges, Assumption 1's intended successors, labels and rewards.
#include <gtest/gtest.h>

#include <cmath>
#include <map>

#include "twtlkit/mdp/grid_model.hpp"

namespace twtlkit::mdp {
namespace {

// Builds a scenario from rows of single-character kinds ('.', '#', '~', 'v', '^', '<', '>').
Scenario make_scenario(const std::vector<std::string>& rows, Mobility mobility, double eps, double eps_i) {
  Scenario sc;
  sc.map.rows = static_cast<std::uint32_t>(rows.size());
  sc.map.cols = static_cast<std::uint32_t>(rows[0].size());
  for (const auto& r : rows)
    for (char ch : r) {
      CellKind k = CellKind::Free;
      switch (ch) {
        case '#': k = CellKind::Restricted; break;
        case '~': k = CellKind::Water; break;
        case 'v': k = CellKind::BridgeSouth; break;
        case '^': k = CellKind::BridgeNorth; break;
        case '>': k = CellKind::BridgeEast; break;
        case '<': k = CellKind::BridgeWest; break;
        default: break;
      }
      sc.map.kinds.push_back(k);
    }
  RobotType t;
  t.name = "t";
  t.mobility = mobility;
  t.epsilon = eps;
  t.epsilon_estimate = eps_i;
  sc.robot_types.push_back(t);
  return sc;
}

constexpr Cell C(std::int32_t r, std::int32_t c) { return Cell{r, c}; }

// Successor cell -> true probability for move m at cell c.
std::map<Cell, double> outcome(const GridModel& g, Cell c, Move m) {
  std::map<Cell, double> out;
  const Choice ch = g.mdp.find_choice(g.state_at(c), to_action(m));
  if (!ch.valid()) return out;
  const auto succ = g.mdp.successors(ch);
  const auto prob = g.truth.probabilities(g.mdp, ch);
  for (std::size_t k = 0; k < succ.size(); ++k) out[g.cell_of[succ[k].index()]] = prob[k];
  return out;
}

TEST(GridModel, OpenGridInteriorAndCorners) {
  const Scenario sc = make_scenario({"...", "...", "..."}, Mobility::Aerial, 0.1, 0.2);
  const GridModel g = build_grid_model(sc, 0);
  EXPECT_EQ(g.mdp.num_states(), 9u);
  EXPECT_EQ(g.mdp.action_names().size(), 9u);
  // Interior: all 9 actions; N slips to NW and NE or stays, ε/3 each.
  EXPECT_EQ(g.mdp.num_choices(g.state_at({1, 1})), 9u);
  auto n = outcome(g, {1, 1}, Move::N);
  ASSERT_EQ(n.size(), 4u);
  EXPECT_DOUBLE_EQ(n[C(0, 1)], 0.9);
  EXPECT_NEAR(n[C(0, 0)], 0.1 / 3, 1e-15);
  EXPECT_NEAR(n[C(0, 2)], 0.1 / 3, 1e-15);
  EXPECT_NEAR(n[C(1, 1)], 0.1 / 3, 1e-15);
  // Diagonal NE slips to N and E.
  auto ne = outcome(g, {1, 1}, Move::NE);
  EXPECT_DOUBLE_EQ(ne[C(0, 2)], 0.9);
  EXPECT_TRUE(ne.count(C(0, 1)) && ne.count(C(1, 2)) && ne.count(C(1, 1)));
  // Corner (0,0): N, NE, NW, W, SW unavailable; E slips only SE or stays (NE is off-grid).
  const MdpState corner = g.state_at({0, 0});
  EXPECT_EQ(g.mdp.num_choices(corner), 4u);  // E, SE, S, Stay
  for (Move m : {Move::N, Move::NE, Move::NW, Move::W, Move::SW})
    EXPECT_FALSE(g.mdp.find_choice(corner, to_action(m)).valid());
  auto e = outcome(g, {0, 0}, Move::E);
  ASSERT_EQ(e.size(), 3u);
  EXPECT_DOUBLE_EQ(e[C(0, 1)], 0.9);
  EXPECT_DOUBLE_EQ(e[C(1, 1)], 0.05);
  EXPECT_DOUBLE_EQ(e[C(0, 0)], 0.05);
  // SE from the corner: both side moves (E and S) allowed.
  auto se = outcome(g, {0, 0}, Move::SE);
  EXPECT_EQ(se.size(), 4u);
  // Along the north wall, W from (0,1): slips to NW (off-grid, no) and SW (1,0), or stays.
  auto w = outcome(g, {0, 1}, Move::W);
  EXPECT_EQ(w.size(), 3u);
  EXPECT_DOUBLE_EQ(w[C(1, 0)], 0.05);
  // Stay is deterministic.
  auto st = outcome(g, {2, 2}, Move::Stay);
  ASSERT_EQ(st.size(), 1u);
  EXPECT_DOUBLE_EQ(st[C(2, 2)], 1.0);
}

TEST(GridModel, EveryRowSumsToOneAndRespectsAssumption1) {
  for (Mobility mob : {Mobility::Ground, Mobility::Aerial}) {
    const Scenario sc = make_scenario({"..#..", ".~v~.", "..^..", "#.<>.", "....."}, mob, 0.25, 0.3);
    const GridModel g = build_grid_model(sc, 0);
    for (std::uint32_t ci = 0; ci < g.mdp.num_choices(); ++ci) {
      const Choice c(ci);
      const auto p = g.truth.probabilities(g.mdp, c);
      double sum = 0.0;
      for (double x : p) sum += x;
      EXPECT_NEAR(sum, 1.0, 1e-12);
      ASSERT_EQ(g.mdp.intended(c).size(), 1u);  // ε_i < 1/2: only the intended cell
      EXPECT_GE(p[0], 1.0 - 0.25 - 1e-15);
      EXPECT_GE(p[0], 1.0 - 0.3);
      for (std::size_t k = 1; k < p.size(); ++k) EXPECT_LT(p[k], 1.0 - 0.3);
      // The intended cell of a move is the move's own target.
      const Move m = static_cast<Move>(g.mdp.action(c).value());
      const Cell from = g.cell_of[g.mdp.state_of(c).index()];
      const Cell to = g.cell_of[g.mdp.intended(c)[0].index()];
      EXPECT_EQ(to.row, from.row + offset(m)[0]);
      EXPECT_EQ(to.col, from.col + offset(m)[1]);
    }
  }
}

TEST(GridModel, WaterAndRestrictedCells) {
  const Scenario sc = make_scenario({".~.", "#..", "..."}, Mobility::Ground, 0.1, 0.2);
  const GridModel ground = build_grid_model(sc, 0);
  EXPECT_EQ(ground.mdp.num_states(), 7u);
  EXPECT_FALSE(ground.state_at({0, 1}).valid());
  EXPECT_FALSE(ground.state_at({1, 0}).valid());
  EXPECT_FALSE(ground.state_at({5, 5}).valid());
  // From (0,0): E is water, S restricted -> unavailable; SE available; its slips E/S are not.
  const MdpState s = ground.state_at({0, 0});
  EXPECT_FALSE(ground.mdp.find_choice(s, to_action(Move::E)).valid());
  EXPECT_FALSE(ground.mdp.find_choice(s, to_action(Move::S)).valid());
  auto se = outcome(ground, {0, 0}, Move::SE);
  ASSERT_EQ(se.size(), 2u);
  EXPECT_DOUBLE_EQ(se[C(1, 1)], 0.9);
  EXPECT_DOUBLE_EQ(se[C(0, 0)], 0.1);  // all slip mass stays
  // A drone may fly over water but not into restricted cells.
  Scenario air = sc;
  air.robot_types[0].mobility = Mobility::Aerial;
  const GridModel drone = build_grid_model(air, 0);
  EXPECT_EQ(drone.mdp.num_states(), 8u);
  EXPECT_TRUE(drone.mdp.find_choice(drone.state_at({0, 0}), to_action(Move::E)).valid());
  EXPECT_FALSE(drone.mdp.find_choice(drone.state_at({0, 0}), to_action(Move::S)).valid());
}

TEST(GridModel, OneWayBridges) {
  // Column 1 is a southward bridge across a river.
  const Scenario sc = make_scenario({"...", "~v~", "..."}, Mobility::Ground, 0.1, 0.2);
  const GridModel g = build_grid_model(sc, 0);
  const MdpState bridge = g.state_at({1, 1});
  ASSERT_TRUE(bridge.valid());
  // Enter only by S from the north; not diagonally, not from the south.
  EXPECT_TRUE(g.mdp.find_choice(g.state_at({0, 1}), to_action(Move::S)).valid());
  EXPECT_FALSE(g.mdp.find_choice(g.state_at({0, 0}), to_action(Move::SE)).valid());
  EXPECT_FALSE(g.mdp.find_choice(g.state_at({2, 1}), to_action(Move::N)).valid());
  // Leave only by S; Stay allowed.
  EXPECT_EQ(g.mdp.num_choices(bridge), 2u);
  EXPECT_TRUE(g.mdp.find_choice(bridge, to_action(Move::S)).valid());
  EXPECT_TRUE(g.mdp.find_choice(bridge, to_action(Move::Stay)).valid());
  // Moving S onto the bridge: side cells are water, so the slip mass stays put.
  auto onto = outcome(g, {0, 1}, Move::S);
  ASSERT_EQ(onto.size(), 2u);
  EXPECT_DOUBLE_EQ(onto[C(0, 1)], 0.1);
  // Moving S off the bridge: SW/SE are not allowed from a bridge.
  auto off = outcome(g, {1, 1}, Move::S);
  ASSERT_EQ(off.size(), 2u);
  EXPECT_DOUBLE_EQ(off[C(2, 1)], 0.9);
  // Northward bridge and E/W bridges.
  EXPECT_TRUE(move_allowed(sc.map, {0, 1}, Move::S, Mobility::Ground));
  const Scenario sc2 = make_scenario({".^.", ".>.", ".<."}, Mobility::Ground, 0.1, 0.2);
  EXPECT_FALSE(move_allowed(sc2.map, {1, 1}, Move::N, Mobility::Ground));  // leave '>' only eastward
  EXPECT_TRUE(move_allowed(sc2.map, {1, 1}, Move::E, Mobility::Ground));
  EXPECT_TRUE(move_allowed(sc2.map, {1, 0}, Move::E, Mobility::Ground));   // enter '>' eastward
  EXPECT_FALSE(move_allowed(sc2.map, {1, 2}, Move::W, Mobility::Ground));  // into '>' against its direction
  EXPECT_TRUE(move_allowed(sc2.map, {2, 2}, Move::W, Mobility::Ground));   // into '<' westward
  EXPECT_FALSE(move_allowed(sc2.map, {0, 0}, Move::E, Mobility::Ground));  // into '^' sideways
  // Aerial robots ignore bridges.
  EXPECT_TRUE(move_allowed(sc.map, {2, 1}, Move::N, Mobility::Aerial));
  EXPECT_TRUE(move_allowed(sc.map, {0, 0}, Move::SE, Mobility::Aerial));
}

TEST(GridModel, EpsilonZeroIsDeterministicAndLargeEstimateWidensIntended) {
  const Scenario sc = make_scenario({"...", "..."}, Mobility::Aerial, 0.0, 0.0);
  const GridModel g = build_grid_model(sc, 0);
  for (std::uint32_t ci = 0; ci < g.mdp.num_choices(); ++ci) EXPECT_EQ(g.mdp.successors(Choice(ci)).size(), 1u);
  // ε = 0.6, ε_i = 0.8 at corner (0,0) moving E: intended (0,1) 0.4; slips SE or stay, 0.3 each.
  const Scenario wide = make_scenario({"...", "..."}, Mobility::Aerial, 0.6, 0.8);
  const GridModel w = build_grid_model(wide, 0);
  const Choice c = w.mdp.find_choice(w.state_at({0, 0}), to_action(Move::E));
  // 1 − ε_i = 0.2: the intended cell (0.4) and both slip outcomes (0.3) are all "intended".
  EXPECT_EQ(w.mdp.intended(c).size(), 3u);
}

TEST(GridModel, LabelsAndRewards) {
  Scenario sc = make_scenario({"...", "..."}, Mobility::Ground, 0.1, 0.2);
  sc.regions.push_back(Region{"B", {{0, 0}, {1, 2}}, true, std::nullopt});
  sc.regions.push_back(Region{"A", {{0, 0}}, true, std::nullopt});
  sc.regions.push_back(Region{"grey", {{1, 1}, {1, 2}}, false, std::string("g")});
  sc.robot_types[0].rewards.push_back(RewardRule{std::string("grey"), {}, 5.0});
  sc.robot_types[0].rewards.push_back(RewardRule{std::nullopt, {{1, 2}}, 1.5});
  const GridModel g = build_grid_model(sc, 0);
  ASSERT_EQ(g.mdp.propositions(), (std::vector<std::string>{"A", "B"}));  // sorted, no grey
  const auto l00 = g.mdp.label(g.state_at({0, 0}));
  EXPECT_EQ(std::vector<PropositionIndex>(l00.begin(), l00.end()), (std::vector<PropositionIndex>{0, 1}));
  EXPECT_TRUE(g.mdp.label(g.state_at({1, 1})).empty());
  const auto reward_at = [&](Cell c) { return g.mdp.reward(g.mdp.first_choice(g.state_at(c))); };
  EXPECT_DOUBLE_EQ(reward_at({0, 0}), 0.0);
  EXPECT_DOUBLE_EQ(reward_at({1, 1}), 5.0);
  EXPECT_DOUBLE_EQ(reward_at({1, 2}), 6.5);
  // The reward does not depend on the action.
  const MdpState s = g.state_at({1, 1});
  for (Choice c = g.mdp.first_choice(s); c < g.mdp.end_choice(s); c = Choice(c.value() + 1))
    EXPECT_DOUBLE_EQ(g.mdp.reward(c), 5.0);
  EXPECT_THROW((void)build_grid_model(sc, 3), std::invalid_argument);
}

}  // namespace
}  // namespace twtlkit::mdp
