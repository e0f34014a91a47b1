#pragma once
// The 4×4 test world shared by bound_test and rederive_test: start A (0,0), goal region B (3,3), a
// wall cell at (1,1); one ground robot type with ε = 0.1, ε_i = 0.2; the task [H^1 B]^[0,6].
#include <optional>
#include <string>

namespace twtlkit::test {

/// `robots` robots r1… of that type, all starting at A; `episode_length` when given (else the
/// scenario's default, max ‖φ_k‖).
inline std::string tiny_world(int robots, std::optional<int> episode_length = std::nullopt) {
  std::string yaml = R"(name: tiny
grid:
  - "A . . ."
  - ". # . ."
  - ". . . ."
  - ". . . B"
regions:
  A: {code: A}
  B: {code: B}
robot_types:
  bot: {mobility: ground, epsilon: 0.1, epsilon_estimate: 0.2}
robots:
)";
  for (int r = 1; r <= robots; ++r) yaml += "  - {id: r" + std::to_string(r) + ", type: bot, start: A}\n";
  yaml += "tasks:\n  - {name: reachB, formula: \"[H^1 B]^[0,6]\", threshold: 0.5}\n";
  if (episode_length) yaml += "episode_length: " + std::to_string(*episode_length) + "\n";
  return yaml;
}

}  // namespace twtlkit::test
