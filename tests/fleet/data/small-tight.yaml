# small.yaml with thresholds so high that the three robots meet them (static bounds) but the two
# ground robots alone do not: losing the drone d1 mid-run stops the run (fleet_fault_test.cpp).
name: small
grid:
  - "A  .  .  ."
  - ".  .  g  ."
  - ".  #  g  ."
  - ".  .  .  B"
regions:
  A: {code: A}
  B: {code: B}
  grey: {code: g, proposition: false}
robot_types:
  drone: {mobility: aerial, epsilon: 0.1, epsilon_estimate: 0.2,
          rewards: [{label: grey, reward: 2}]}
  ground: {mobility: ground, epsilon: 0.1, epsilon_estimate: 0.25,
           rewards: [{label: A, reward: 1}]}
robots:
  - {id: d1, type: drone, start: A}
  - {id: g1, type: ground, start: B}
  - {id: g2, type: ground, start: A}
tasks:
  - {name: shuttle, formula: "[H^1 B]^[0,8] * [H^1 A]^[0,8]", threshold: 0.99}
  - {name: visitB, formula: "[H^1 B]^[0,10]", threshold: 0.95}
