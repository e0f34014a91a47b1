#include "twtlkit/mdp/scenario.hpp"

#include <algorithm>

namespace twtlkit::mdp {
namespace {

template <class Range, class Key>
std::optional<std::size_t> find_by(const Range& range, std::string_view name, Key key) {
  for (std::size_t i = 0; i < range.size(); ++i)
    if (key(range[i]) == name) return i;
  return std::nullopt;
}

}  // namespace

std::vector<std::string> proposition_names(const Scenario& scenario) {
  std::vector<std::string> names;
  for (const auto& r : scenario.regions)
    if (r.proposition) names.push_back(r.name);
  std::sort(names.begin(), names.end());
  names.erase(std::unique(names.begin(), names.end()), names.end());
  return names;
}

std::optional<std::size_t> find_region(const Scenario& scenario, std::string_view name) {
  return find_by(scenario.regions, name, [](const Region& r) -> const std::string& { return r.name; });
}
std::optional<std::size_t> find_robot_type(const Scenario& scenario, std::string_view name) {
  return find_by(scenario.robot_types, name, [](const RobotType& r) -> const std::string& { return r.name; });
}
std::optional<std::size_t> find_robot(const Scenario& scenario, std::string_view id) {
  return find_by(scenario.robots, id, [](const Robot& r) -> const std::string& { return r.id; });
}
std::optional<std::size_t> find_task(const Scenario& scenario, std::string_view name) {
  return find_by(scenario.tasks, name, [](const Task& t) -> const std::string& { return t.name; });
}

bool cell_allowed(const GridMap& map, Cell c, Mobility mobility) {
  if (!map.in_bounds(c)) return false;
  switch (map.kind(c)) {
    case CellKind::Restricted: return false;
    case CellKind::Water: return mobility == Mobility::Aerial;
    default: return true;
  }
}

double cell_reward(const Scenario& scenario, const RobotType& type, Cell c) {
  double total = 0.0;
  for (const auto& rule : type.rewards) {
    bool covers = std::find(rule.cells.begin(), rule.cells.end(), c) != rule.cells.end();
    if (!covers && rule.label) {
      if (auto r = find_region(scenario, *rule.label)) {
        const auto& cells = scenario.regions[*r].cells;
        covers = std::binary_search(cells.begin(), cells.end(), c);
      }
    }
    if (covers) total += rule.reward;
  }
  return total;
}

std::string to_string(Cell c) {
  // Appending (rather than "(" + std::to_string(...)) avoids GCC 12's false -Wrestrict positive.
  std::string out(1, '(');
  out += std::to_string(c.row);
  out += ',';
  out += std::to_string(c.col);
  out += ')';
  return out;
}

}  // namespace twtlkit::mdp
