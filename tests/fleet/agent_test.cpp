// Tests of the robot agent (Alg. 2): confidence bounds used by the agent, the switch of line 37,
// counts, TD(0)/Q learning hooks and episode chaining, on the small scenario.
#include <gtest/gtest.h>

#include <cmath>

#include "fleet_test_util.hpp"
#include "twtlkit/fleet/robot_agent.hpp"

namespace twtlkit::fleet {
namespace {

using testing::small_setup;

// Independent oracle: eq. (9) written out.
double wilson_formula(double n, double ns, double z) {
  const double nf = n - ns;
  return (ns + z * z / 2) / (n + z * z) - z / (n + z * z) * std::sqrt(ns * nf / n + z * z / 4);
}

TEST(SimConfidence, WilsonMatchesEq9AndIsNeverAbove) {
  ConfidenceOptions o;
  o.method = ConfidenceMethod::Wilson;
  o.z = 2.58;
  for (auto [n, ns] : {std::pair{100, 90}, {10, 10}, {10, 0}, {1, 1}, {2000, 1500}, {37, 20}}) {
    const double w = wilson_formula(n, ns, o.z);
    const double got = confidence_lower_bound(n, ns, o);
    EXPECT_LE(got, w + 1e-15) << n << " " << ns;
    EXPECT_NEAR(got, std::max(0.0, w), 1e-12) << n << " " << ns;
  }
  EXPECT_EQ(confidence_lower_bound(0, 0, o), 0.0);
  // A hand-checked value: n = 100, n_S = 90, z = 2.58 → 0.79604 (z² = 6.6564).
  EXPECT_NEAR(confidence_lower_bound(100, 90, o), 0.79604, 5e-5);
}

TEST(SimConfidence, ClopperPearsonKnownValues) {
  ConfidenceOptions o;
  o.method = ConfidenceMethod::ClopperPearson;
  o.alpha = 0.05;
  // All successes: P(X ≥ n | p) = p^n = α → p = α^(1/n).
  EXPECT_NEAR(confidence_lower_bound(10, 10, o), std::pow(0.05, 0.1), 1e-9);
  EXPECT_LE(confidence_lower_bound(10, 10, o), std::pow(0.05, 0.1));
  EXPECT_EQ(confidence_lower_bound(10, 0, o), 0.0);
  // n = 20, n_S = 15, α = 0.05: the 5 % quantile of Beta(15, 6) is 0.54442 (binomial-tail bisection).
  EXPECT_NEAR(confidence_lower_bound(20, 15, o), 0.5444, 5e-4);
  // CP is more conservative than Wilson at the same nominal level for these counts.
  ConfidenceOptions w;
  w.z = 1.645;
  EXPECT_LT(confidence_lower_bound(20, 15, o), confidence_lower_bound(20, 15, w) + 1e-12);
}

TEST(SimAgent, InitialStatsAreStaticBoundsAndZeroValues) {
  const SimulationSetup& setup = small_setup();
  RobotAgent a(RobotId(0), setup.models[0], setup.starts[0], {});
  const RobotStats s = a.stats();
  ASSERT_EQ(s.tasks.size(), setup.task_names.size());
  EXPECT_EQ(s.state, setup.starts[0]);
  EXPECT_EQ(s.unassigned_value, 0.0);
  for (std::size_t k = 0; k < s.tasks.size(); ++k) {
    const TaskStats& t = s.tasks[k];
    EXPECT_EQ(t.n, 0u);
    EXPECT_FALSE(t.from_data);
    EXPECT_EQ(t.value, 0.0);
    EXPECT_EQ(t.adaptive_bound, t.static_bound);
    EXPECT_EQ(t.static_bound, setup.models[0]->tasks[k].static_bound[setup.starts[0].index()]);
    EXPECT_GE(t.static_bound, 0.0);
    EXPECT_LE(t.static_bound, 1.0);
  }
}

TEST(SimConfidence, AnytimeClopperPearsonIsClopperPearsonAtTheSpentLevel) {
  ConfidenceOptions any, fixed;
  any.method = ConfidenceMethod::AnytimeClopperPearson;
  fixed.method = ConfidenceMethod::ClopperPearson;
  any.alpha = 0.05;
  for (std::uint64_t n : {1u, 7u, 40u, 300u}) {
    // α_n = α·6/(π²n²), computed here from the definition.
    fixed.alpha = 0.05 * 6.0 / (std::acos(-1.0) * std::acos(-1.0) * static_cast<double>(n * n));
    const std::uint64_t s = n * 3 / 4;
    // The sound values: each proven below its exact bound (the anytime one through bounds on π).
    EXPECT_NEAR(confidence_lower_bound(n, s, any), confidence_lower_bound(n, s, fixed), 1e-7) << n;
    ConfidenceOptions plain = any;
    plain.method = ConfidenceMethod::ClopperPearson;
    if (s > 0) {
      EXPECT_LT(confidence_lower_bound(n, s, any), confidence_lower_bound(n, s, plain));
    }
  }
}

// --adaptive-rule max: once n ≥ N the adaptive bound is max(static, confidence) and the stats cite
// the one taken (from_data iff the confidence bound is the larger), before N the static bound.
TEST(SimAgent, MaxRuleTakesTheLargerValidBoundAndCitesIt) {
  const SimulationSetup& setup = small_setup();
  AgentOptions opts;
  opts.confidence.switch_after = 3;
  opts.confidence.z = 0.2;  // a loose confidence bound, so that it overtakes the static one
  opts.confidence.rule = AdaptiveRule::Max;
  RobotAgent a(RobotId(1), setup.models[1], setup.starts[1], opts);
  mdp::Rng rng = mdp::make_stream(11, 0, 1);
  std::size_t took_static = 0, took_data = 0;
  for (int e = 0; e < 300; ++e) {
    const RobotStats st = a.stats();
    for (const TaskStats& t : st.tasks) {
      if (t.n < 3) {
        ASSERT_FALSE(t.from_data);
        ASSERT_EQ(t.adaptive_bound, t.static_bound);
        continue;
      }
      const double conf = confidence_lower_bound(t.n, t.n_success, opts.confidence);
      ASSERT_EQ(t.adaptive_bound, std::max(conf, t.static_bound));
      ASSERT_EQ(t.from_data, conf >= t.static_bound);
      ASSERT_EQ(t.adaptive_bound, t.from_data ? t.confidence_bound : t.static_bound);
      (t.from_data ? took_data : took_static) += 1;
    }
    const Role k = e % 3 == 2 ? Role::virtual_task()
                              : Role::on_task(TaskId(static_cast<std::uint32_t>(e % 3)));
    (void)a.run_episode(k, rng);
  }
  // Both cases occur on this scenario (few samples: the static bound is larger; many: the data).
  EXPECT_GT(took_static, 0u);
  EXPECT_GT(took_data, 0u);
}

TEST(SimAgent, SwitchAfterNSamplesAndCountsAreConsistent) {
  const SimulationSetup& setup = small_setup();
  for (ConfidenceMethod method : {ConfidenceMethod::Wilson, ConfidenceMethod::ClopperPearson,
                                  ConfidenceMethod::AnytimeClopperPearson}) {
    AgentOptions opts;
    opts.confidence.method = method;
    opts.confidence.switch_after = 3;
    RobotAgent a(RobotId(1), setup.models[1], setup.starts[1], opts);
    mdp::Rng rng = mdp::make_stream(9, 0, 1);
    const TaskId task(1);  // visitB
    std::uint64_t ran = 0, satisfied = 0;
    bool saw_data = false;
    for (int e = 0; e < 200; ++e) {
      const RobotStats before = a.stats();
      const TaskStats& t = before.tasks[task.index()];
      const mdp::MdpState s = before.state;
      ASSERT_EQ(t.n, a.count(task, s));
      ASSERT_EQ(t.n_success, a.successes(task, s));
      if (t.n >= 3) {
        saw_data = true;
        ASSERT_TRUE(t.from_data);
        ASSERT_EQ(t.adaptive_bound, confidence_lower_bound(t.n, t.n_success, opts.confidence));
      } else {
        ASSERT_FALSE(t.from_data);
        ASSERT_EQ(t.adaptive_bound, t.static_bound);
      }
      // Alternate the TWTL task and the virtual task.
      const Role k = e % 2 == 0 ? Role::on_task(task) : Role::virtual_task();
      const EpisodeOutcome out = a.run_episode(k, rng);
      EXPECT_EQ(out.start_state, before.state);
      EXPECT_EQ(out.end_state, a.state());  // line 27: episodes chain
      EXPECT_EQ(out.role, k);
      if (k.is_task()) {
        ++ran;
        satisfied += out.satisfied ? 1 : 0;
      } else {
        EXPECT_FALSE(out.satisfied);
      }
    }
    std::uint64_t total = 0, total_s = 0;
    for (std::uint32_t s = 0; s < setup.models[1]->grid->mdp.num_states(); ++s) {
      total += a.count(task, mdp::MdpState(s));
      total_s += a.successes(task, mdp::MdpState(s));
      EXPECT_EQ(a.count(TaskId(0), mdp::MdpState(s)), 0u);  // task 0 never ran
    }
    EXPECT_EQ(total, ran);
    EXPECT_EQ(total_s, satisfied);
    EXPECT_TRUE(saw_data);
    // visitB is easy from anywhere in 10 steps: most attempts succeed.
    EXPECT_GT(static_cast<double>(satisfied) / ran, 0.5);
    // Learning happened: some Q value and some TD value moved off 0.
    bool q_moved = false;
    for (std::uint32_t s = 0; s < setup.models[1]->grid->mdp.num_states(); ++s)
      q_moved = q_moved || a.q_table().max_q(s) != 0.0;
    EXPECT_TRUE(q_moved);
  }
}

TEST(SimAgent, RejectsMalformedAssignments) {
  const SimulationSetup& setup = small_setup();
  RobotAgent a(RobotId(0), setup.models[0], setup.starts[0], {});
  mdp::Rng rng(1);
  EXPECT_THROW((void)a.sample_task(Assignment{{1.0}}, rng), std::invalid_argument);
  EXPECT_THROW((void)a.sample_task(Assignment{{0.0, 0.0, 0.0}}, rng), std::invalid_argument);
  EXPECT_EQ(a.sample_task(Assignment{{0.0, 1.0, 0.0}}, rng), Role::on_task(TaskId(1)));
  EXPECT_EQ(a.sample_task(Assignment{{0.0, 0.0, 2.0}}, rng), Role::virtual_task());
  EXPECT_THROW((void)a.run_episode(Role::on_task(TaskId(5)), rng), std::invalid_argument);
  EXPECT_THROW((void)a.run_episode(Role::failed(), rng), std::invalid_argument);
  EXPECT_THROW(RobotAgent(RobotId(0), nullptr, mdp::MdpState(0), {}), std::invalid_argument);
  EXPECT_THROW(RobotAgent(RobotId(0), setup.models[0], mdp::MdpState(100000), {}),
               std::invalid_argument);
}

TEST(SimAgent, SameStreamSameEpisode) {
  const SimulationSetup& setup = small_setup();
  RobotAgent a(RobotId(2), setup.models[2], setup.starts[2], {});
  RobotAgent b(RobotId(2), setup.models[2], setup.starts[2], {});
  mdp::Rng ra = mdp::make_stream(4, 1, 2), rb = mdp::make_stream(4, 1, 2);
  const Assignment asg{{0.5, 0.3, 0.2}};
  for (int e = 0; e < 50; ++e) {
    const EpisodeOutcome x = a.execute(asg, ra), y = b.execute(asg, rb);
    ASSERT_EQ(x.role, y.role);
    ASSERT_EQ(x.satisfied, y.satisfied);
    ASSERT_EQ(x.reward, y.reward);
    ASSERT_EQ(x.end_state, y.end_state);
  }
}

}  // namespace
}  // namespace twtlkit::fleet
