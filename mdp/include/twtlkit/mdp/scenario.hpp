#pragma once
// Scenario: the value types of a multi-robot grid world (paper §2.3 and §5): a grid map of cell kinds,
// named regions (the atomic propositions, plus label-only areas such as the paper's grey cells that
// carry rewards but are unknown to the robots' tasks), robot types (mobility, true slip ε, the robot's
// estimate ε_i ≥ ε, reward map), robots, TWTL tasks with thresholds, the episode length T and an
// optional list of robot failures for the simulator (Remark 3). Plain data; the YAML reader
// (scenario_yaml.hpp) validates everything, so a Scenario it returns is consistent.
//
// Cells are (row, col) with row 0 the northern row and col 0 the western column.

#include <compare>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "twtlkit/logic/diagnostic.hpp"
#include "twtlkit/logic/formula.hpp"

namespace twtlkit::mdp {

struct Cell {
  std::int32_t row = 0;
  std::int32_t col = 0;
  friend constexpr auto operator<=>(Cell, Cell) = default;
};

/// What a grid cell is, for movement. Label-only areas and region codes are Free cells with labels.
///  - Free: every robot may enter, stay and leave.
///  - Restricted (`#`): no robot may enter (no MDP state for it).
///  - Water (`~`): aerial robots treat it as Free; ground robots may not enter it.
///  - Bridge{South,North,East,West} (`v` `^` `>` `<`): one-way bridges. Aerial robots treat them as
///    Free. A ground robot may ENTER a bridge cell only by the move whose direction is the bridge's
///    (e.g. `v`: only by S, from the cell north of it), may LEAVE it only by that same move, and may
///    Stay on it. No diagonal moves on or off a bridge for ground robots. So a ground robot crosses a
///    `v` bridge only southward, one cell per step.
enum class CellKind : std::uint8_t {
  Free,
  Restricted,
  Water,
  BridgeNorth,
  BridgeSouth,
  BridgeEast,
  BridgeWest,
};

enum class Mobility : std::uint8_t { Ground, Aerial };

/// Rows × cols cell kinds, row-major.
struct GridMap {
  std::uint32_t rows = 0;
  std::uint32_t cols = 0;
  std::vector<CellKind> kinds;  ///< size rows·cols, index row·cols + col

  [[nodiscard]] bool in_bounds(Cell c) const {
    return c.row >= 0 && c.col >= 0 && static_cast<std::uint32_t>(c.row) < rows &&
           static_cast<std::uint32_t>(c.col) < cols;
  }
  [[nodiscard]] std::size_t index(Cell c) const {
    return static_cast<std::size_t>(c.row) * cols + static_cast<std::size_t>(c.col);
  }
  [[nodiscard]] CellKind kind(Cell c) const { return kinds[index(c)]; }
};

/// A named set of cells. `proposition` regions are the atomic propositions TWTL tasks may use;
/// label-only regions (proposition = false, e.g. `grey`) serve reward maps only and are not part of
/// the robots' labeling function.
struct Region {
  std::string name;
  std::vector<Cell> cells;      ///< non-empty, sorted row-major, no duplicates
  bool proposition = true;
  std::optional<std::string> code;  ///< the map cell code that defines it (e.g. "S1", "g"), if any
};

/// One reward rule: `reward` for every cell of the region named `label` and every cell in `cells`.
/// The reward of a cell is the SUM of the rules that cover it (0 when none does).
struct RewardRule {
  std::optional<std::string> label;  ///< a region name (proposition or label-only)
  std::vector<Cell> cells;
  double reward = 0.0;
};

struct RobotType {
  std::string name;
  Mobility mobility = Mobility::Ground;
  double epsilon = 0.0;           ///< true slip probability; ONLY the simulator may use it
  double epsilon_estimate = 0.0;  ///< ε_i of Assumption 1, ε ≤ ε_i < 1; what the robot knows
  std::vector<RewardRule> rewards;
};

struct Robot {
  std::string id;
  std::size_t type = 0;  ///< index into Scenario::robot_types
  Cell start;            ///< allowed for the type's mobility (a start region must have one cell)
};

struct Task {
  std::string name;
  std::string formula_text;  ///< as written in the scenario
  logic::FormulaRef formula; ///< parsed; its propositions are proposition regions
  double threshold = 0.0;    ///< P_k in [0, 1)
};

/// Robot `robot` (index into Scenario::robots) fails at the start of episode `episode` (0-based)
/// and stays failed; used by the simulator's re-planning (Remark 3).
struct Failure {
  std::size_t robot = 0;
  std::uint64_t episode = 0;
};

struct Scenario {
  std::string name;
  std::string file;  ///< where it was read from ("" when built in code)
  GridMap map;
  std::vector<Region> regions;  ///< in file order
  std::vector<RobotType> robot_types;
  std::vector<Robot> robots;
  std::vector<Task> tasks;
  std::uint64_t episode_length = 0;  ///< T; the reader defaults it to max ‖φ_k‖
  std::vector<Failure> failures;
};

// ---- small queries, O(size of the scenario)

/// The proposition region names, sorted (this order is the MDP labels' proposition order).
[[nodiscard]] std::vector<std::string> proposition_names(const Scenario& scenario);

/// Index of the region, robot type, robot or task with this name/id, or nullopt.
[[nodiscard]] std::optional<std::size_t> find_region(const Scenario& scenario, std::string_view name);
[[nodiscard]] std::optional<std::size_t> find_robot_type(const Scenario& scenario, std::string_view name);
[[nodiscard]] std::optional<std::size_t> find_robot(const Scenario& scenario, std::string_view id);
[[nodiscard]] std::optional<std::size_t> find_task(const Scenario& scenario, std::string_view name);

/// True when a robot of this mobility may occupy `c` (in bounds, not restricted, not water for
/// ground robots).
[[nodiscard]] bool cell_allowed(const GridMap& map, Cell c, Mobility mobility);

/// Reward of cell `c` for robot type `type`: the sum of its reward rules covering `c`.
[[nodiscard]] double cell_reward(const Scenario& scenario, const RobotType& type, Cell c);

/// "(row,col)" for messages.
[[nodiscard]] std::string to_string(Cell c);

}  // namespace twtlkit::mdp
