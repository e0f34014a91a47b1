// The paper scenario end to end: Table 2's DFAs (normal and relaxed) × every robot type's grid
// MDP. Oracles: logic's semantics monitor on the words of sampled runs (product acceptance must
// equal word ⊨ φ, resp. word ⊨ φ(τ) for some τ on the relaxed product), and the nominal run of π^ε
// (always the intended successor realizing eq. 8) reaching F⊗ in exactly D(p0) steps.
#include <gtest/gtest.h>

#include <random>

#include "twtlkit/automata/construct.hpp"
#include "twtlkit/logic/monitor.hpp"
#include "twtlkit/mdp/grid_model.hpp"
#include "twtlkit/mdp/pi_eps.hpp"
#include "twtlkit/mdp/scenario_yaml.hpp"

namespace twtlkit::mdp {
namespace {

const Scenario& paper() {
  static const Scenario sc = [] {
    auto r = read_scenario_file(std::string(TWTLKIT_SOURCE_DIR) + "/specs/paper-case1.yaml");
    if (!r.scenario) throw std::runtime_error(logic::render(r.diagnostics));
    return *r.scenario;
  }();
  return sc;
}

// Runs `steps` steps from the initial state of `start` under `policy`, sampling successors with the
// TRUE dynamics; returns the final product state and fills `word` with the letters read.
ProductState run(const GridModel& g, const ProductMdp& p, const Policy& policy, MdpState start,
                 std::size_t steps, const std::vector<logic::Letter>& letters, std::mt19937_64& rng,
                 logic::Word& word) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  ProductState x = p.initial_state(start);
  MdpState s = start;
  word.assign(1, letters[s.index()]);
  for (std::size_t t = 0; t < steps; ++t) {
    const ProductChoice c = policy.at(x);
    if (p.absorbing(x)) {
      // Keep moving in the MDP (the word goes on) while the product stays absorbed.
      const Choice mc = g.mdp.first_choice(s);
      s = g.mdp.successors(mc)[g.truth.sample(g.mdp, mc, u(rng))];
    } else {
      const Choice mc = p.mdp_choice(c);
      const std::size_t k = g.truth.sample(g.mdp, mc, u(rng));
      s = g.mdp.successors(mc)[k];
      x = p.successors(c)[k];
      if (!p.rejected(x)) {
        EXPECT_EQ(p.mdp_state(x), s);
      }
    }
    word.push_back(letters[s.index()]);
  }
  return x;
}

TEST(PaperProducts, AcceptanceMatchesTheMonitorAndPiEpsReachesF) {
  const Scenario& sc = paper();
  std::mt19937_64 rng(47);
  for (std::size_t ti = 0; ti < sc.robot_types.size(); ++ti) {
    const GridModel g = build_grid_model(sc, ti);
    const MdpState start = g.state_at(sc.robots[ti * 2].start);  // robots are listed two per type
    ASSERT_EQ(sc.robots[ti * 2].type, ti);
    for (std::size_t k = 0; k < sc.tasks.size(); k += 2) {  // φ1 and φ3 (φ4 = φ3; φ2 like φ1)
      const logic::Formula& f = *sc.tasks[k].formula;
      for (automata::DfaKind kind : {automata::DfaKind::Normal, automata::DfaKind::Relaxed}) {
        SCOPED_TRACE(sc.robot_types[ti].name + " " + sc.tasks[k].name +
                     (kind == automata::DfaKind::Normal ? " normal" : " relaxed"));
        const automata::Dfa dfa = automata::to_dfa(f, kind);
        const ProductMdp p = build_product(g.mdp, dfa);
        const auto d = distance_to_accepting(p);
        const Policy pi = pi_eps_policy(p, d);
        const auto letters = letters_for(g.mdp, dfa.propositions());
        logic::MonitorOptions mo;
        mo.unbounded = kind == automata::DfaKind::Relaxed;
        // Sampled runs under the true dynamics: acceptance == the monitor's verdict.
        logic::Word word;
        int accepted = 0;
        for (int i = 0; i < 200; ++i) {
          const ProductState end = run(g, p, pi, start, sc.episode_length, letters, rng, word);
          const bool sat = logic::earliest_completion(f, dfa.propositions(), word, 0, mo).has_value();
          ASSERT_EQ(p.accepting(end), sat) << "run " << i;
          accepted += sat;
        }
        EXPECT_GT(accepted, 0);
        // The nominal run of π^ε reaches F⊗ in exactly D(p0) steps.
        ProductState x = p.initial_state(start);
        const std::uint32_t d0 = d[x.index()];
        ASSERT_NE(d0, kInfiniteDistance);
        EXPECT_LE(d0, sc.episode_length);
        for (std::uint32_t t = 0; t < d0; ++t) {
          const ProductChoice c = pi.at(x);
          ProductState next = ProductState::invalid();
          for (ProductState y : p.intended(c))
            if (!next.valid() || d[y.index()] < d[next.index()]) next = y;
          ASSERT_EQ(d[next.index()] + 1, d[x.index()]);
          x = next;
        }
        EXPECT_TRUE(p.accepting(x));
      }
    }
  }
}

// Hand-derived shortest nominal schedules on the reconstructed map (cells [row, col]).
// Drone from S1 (0,0), φ1: 7 moves E to W2 (0,7) + hold = 8; 2 moves S to P2 (2,7) + hold = 11;
//   max(5,4) = 5 diagonal-ish moves to O (7,3) + hold = 17.
// Ground robot from S2 (6,7), φ1: to W2 via the northward bridge (3,6): NW, N, N (bridge), N, NE,
//   N = 6 + hold = 7; P2 2 + hold = 10; to O via the southward bridge (3,1): 6 moves W to (2,1),
//   S onto the bridge, S off it, 3 moves to (7,3), hold = 10 + 6 + 2 + 3 + 1 = 22.
// Drone φ3: W1 (2,0) 2 + 1; P1 (5,0) 3 + 1; O 3 + 1 = 11.
// Ground φ3: (4,6) 2, bridge 3, (2,6) 4, W1 (2,0) 10, hold 11; (2,1) 12, bridge 13, (4,1) 14,
//   P1 (5,0) 15, hold 16; O 19, hold 20.
TEST(PaperProducts, DistancesFromTheStartsMatchHandSchedules) {
  const Scenario& sc = paper();
  struct Case {
    std::size_t type, task, robot;
    std::uint32_t distance;
  };
  for (const Case& c : {Case{0, 0, 0, 17}, Case{2, 0, 4, 22}, Case{0, 2, 0, 11}, Case{3, 2, 6, 20}}) {
    const GridModel g = build_grid_model(sc, c.type);
    const MdpState start = g.state_at(sc.robots[c.robot].start);
    for (automata::DfaKind kind : {automata::DfaKind::Normal, automata::DfaKind::Relaxed}) {
      const ProductMdp p = build_product(g.mdp, automata::to_dfa(*sc.tasks[c.task].formula, kind));
      const auto d = distance_to_accepting(p);
      EXPECT_EQ(d[p.initial_state(start).index()], c.distance)
          << sc.robot_types[c.type].name << " " << sc.tasks[c.task].name;
    }
  }
}

TEST(PaperProducts, RelaxedPolicyOnThePairProductIsJudgedByTheNormalDfa) {
  const Scenario& sc = paper();
  std::mt19937_64 rng(2);
  const GridModel g = build_grid_model(sc, 2);  // mobile robots 5, 6
  const MdpState start = g.state_at(sc.robots[4].start);
  const logic::Formula& f = *sc.tasks[2].formula;
  const automata::Dfa normal = automata::to_dfa(f);
  const automata::Dfa relaxed = automata::to_relaxed_dfa(f);
  const ProductMdp pr = build_product(g.mdp, relaxed);
  const ProductMdp pair = build_product(g.mdp, normal, relaxed);
  const Policy pi = policy_from_secondary(pair, pr, pi_eps_policy(pr));
  const auto letters = letters_for(g.mdp, normal.propositions());
  logic::Word word;
  for (int i = 0; i < 100; ++i) {
    const ProductState end = run(g, pair, pi, start, sc.episode_length, letters, rng, word);
    ASSERT_EQ(pair.accepting(end), logic::satisfies(f, normal.propositions(), word)) << "run " << i;
  }
}

}  // namespace
}  // namespace twtlkit::mdp
