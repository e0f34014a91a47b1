// Robust step-bounded reachability: hand-checked tiny models at horizons 0, 1, 2 (exact expected
// values beside them), the sound double path against the exact path on thousands of seeded random
// models, both against a brute force over the intervals' vertices, and the metamorphic order
// robust ≤ nominal ≤ cooperative.
#include <gtest/gtest.h>

#include <CGAL/Exact_rational.h>

#include <functional>
#include <random>
#include <string>
#include <vector>

#include "twtlkit/verify/exact_reachability.hpp"
#include "twtlkit/verify/interval_model.hpp"
#include "twtlkit/verify/robust_reachability.hpp"

using namespace twtlkit::verify;
using Q = CGAL::Exact_rational;

namespace {

ExactNumber num(const std::string& text) { return *parse_exact(text); }

// prefix + number, appended (GCC 12 -Wrestrict misfires on "literal" + std::string).
std::string numbered(const char* prefix, std::uint64_t i) {
  std::string out(prefix);
  out += std::to_string(i);
  return out;
}

Q rat(const ExactNumber& n) {
  // Tests may use CGAL directly: p/q text → rational.
  const auto slash = n.text.find('/');
  if (slash == std::string::npos) return Q(std::stol(n.text));
  return Q(std::stol(n.text.substr(0, slash))) / Q(std::stol(n.text.substr(slash + 1)));
}

// s0 → s1 [1/2, 7/10], s0 → g [1/10, 3/10], s0 → f [1/10, 2/5];
// s1 → g [1/3, 1/2], s1 → f [1/2, 2/3]; f → f [1, 1]; g has no choice.
IntervalModel hand_chain() {
  IntervalModelBuilder b(ModelType::Idtmc);
  const auto s0 = b.add_state("s0"), s1 = b.add_state("s1"), g = b.add_state("g"),
             f = b.add_state("f");
  b.add_transition(s0, "", s1, num("1/2"), num("7/10"));
  b.add_transition(s0, "", g, num("1/10"), num("3/10"));
  b.add_transition(s0, "", f, num("1/10"), num("2/5"));
  b.add_transition(s1, "", g, num("1/3"), num("1/2"));
  b.add_transition(s1, "", f, num("1/2"), num("2/3"));
  b.add_transition(f, "", f, num("1"), num("1"));
  return *b.build().model;
}

// s0: a → g [2/5, 3/5], f [2/5, 3/5];  b → s1 [1, 1].   s1: c → g [1/2, 1/2], f [1/2, 1/2].
IntervalModel hand_mdp() {
  IntervalModelBuilder b(ModelType::Imdp);
  const auto s0 = b.add_state("s0"), s1 = b.add_state("s1"), g = b.add_state("g"),
             f = b.add_state("f");
  b.add_transition(s0, "a", g, num("2/5"), num("3/5"));
  b.add_transition(s0, "a", f, num("2/5"), num("3/5"));
  b.add_transition(s0, "b", s1, num("1"), num("1"));
  b.add_transition(s1, "c", g, num("1/2"), num("1/2"));
  b.add_transition(s1, "c", f, num("1/2"), num("1/2"));
  b.add_transition(f, "loop", f, num("1"), num("1"));
  return *b.build().model;
}

const std::vector<bool> kGoalG = {false, false, true, false};

}  // namespace

TEST(RobustReachability, HandChainHorizons012) {
  const IntervalModel m = hand_chain();
  const std::vector<std::uint32_t> hs = {0, 1, 2};
  // Nature min:   V0 = (0, 0, 1, 0); V1(s0) = 1/10, V1(s1) = 1/3;
  //   V2(s0) = 1/2·1/3 + 1/10·1 + 1/10·0 + (free 3/10 → f) = 4/15.
  // Nature max:   V1(s0) = 3/10, V1(s1) = 1/2;
  //   V2(s0) = 1/2·1/2 + 1/10·1 + 1/10·0 = 7/20, free 3/10: 1/5 more to g (up to 3/10),
  //   then 1/10 more to s1 (value 1/2) → 7/20 + 1/5 + 1/20 = 3/5.
  const auto exact_min = exact_robust_reachability(m, kGoalG, hs, Quantifier::Min);
  EXPECT_EQ(exact_min.values[0][0].text, "0");
  EXPECT_EQ(exact_min.values[0][2].text, "1");
  EXPECT_EQ(exact_min.values[1][0].text, "1/10");
  EXPECT_EQ(exact_min.values[1][1].text, "1/3");
  EXPECT_EQ(exact_min.values[2][0].text, "4/15");
  EXPECT_EQ(exact_min.values[2][3].text, "0");
  const auto exact_max = exact_robust_reachability(m, kGoalG, hs, Quantifier::Max);
  EXPECT_EQ(exact_max.values[1][0].text, "3/10");
  EXPECT_EQ(exact_max.values[1][1].text, "1/2");
  EXPECT_EQ(exact_max.values[2][0].text, "3/5");

  const auto fast_min = robust_reachability(m, kGoalG, hs, {Quantifier::Min, false});
  EXPECT_EQ(fast_min.guarantee, Guarantee::SoundLowerBound);
  EXPECT_EQ(fast_min.values[0][0], 0.0);
  EXPECT_EQ(fast_min.values[0][2], 1.0);
  EXPECT_LE(fast_min.values[1][0], 0.1);
  EXPECT_NEAR(fast_min.values[1][0], 0.1, 1e-15);
  EXPECT_LE(fast_min.values[2][0], 4.0 / 15.0);
  EXPECT_NEAR(fast_min.values[2][0], 4.0 / 15.0, 1e-15);
  const auto fast_max = robust_reachability(m, kGoalG, hs, {Quantifier::Max, false});
  EXPECT_NEAR(fast_max.values[2][0], 0.6, 1e-15);
  EXPECT_LE(fast_max.values[2][0], 0.6);
}

TEST(RobustReachability, HandMdpPoliciesAreTimeDependent) {
  const IntervalModel m = hand_mdp();
  const std::vector<std::uint32_t> hs = {0, 1, 2};
  // maxmin: V1(s0) = max(a: 2/5, b: V0(s1) = 0) = 2/5 (a); V2(s0) = max(2/5, V1(s1) = 1/2) = 1/2 (b).
  const auto e = exact_robust_reachability(m, kGoalG, hs, Quantifier::MaxMin, {}, true);
  EXPECT_EQ(e.values[1][0].text, "2/5");
  EXPECT_EQ(e.values[2][0].text, "1/2");
  EXPECT_EQ(m.action_name(e.policy[0 * 4 + 0]), "a");  // 1 step left
  EXPECT_EQ(m.action_name(e.policy[1 * 4 + 0]), "b");  // 2 steps left
  const auto f = robust_reachability(m, kGoalG, hs, {Quantifier::MaxMin, true});
  EXPECT_EQ(m.action_name(f.choice(1, ModelState(0), 4)), "a");
  EXPECT_EQ(m.action_name(f.choice(2, ModelState(0), 4)), "b");
  EXPECT_NEAR(f.values[2][0], 0.5, 1e-15);
  // minmin: V1 = min(2/5, 0) = 0; V2 = min(2/5, 1/2) = 2/5.   maxmax: V1 = 3/5, V2 = 3/5.
  const auto mm = exact_robust_reachability(m, kGoalG, hs, Quantifier::MinMin);
  EXPECT_EQ(mm.values[1][0].text, "0");
  EXPECT_EQ(mm.values[2][0].text, "2/5");
  const auto xx = exact_robust_reachability(m, kGoalG, hs, Quantifier::MaxMax);
  EXPECT_EQ(xx.values[1][0].text, "3/5");
  EXPECT_EQ(xx.values[2][0].text, "3/5");
  // Min on an MDP with real choices is refused.
  EXPECT_THROW((void)robust_reachability(m, kGoalG, hs, {Quantifier::Min, false}), std::invalid_argument);
}

TEST(RobustReachability, GoalAtTimeZeroAndDeadlocks) {
  const IntervalModel m = hand_chain();
  const std::vector<std::uint32_t> h0 = {0};
  // Horizon 0: exactly the goal states.
  const auto r = robust_reachability(m, {true, false, false, false}, h0);
  EXPECT_EQ(r.values[0][0], 1.0);
  EXPECT_EQ(r.values[0][1], 0.0);
  // g has no choice (deadlock): keeps value 0 when it is not a goal.
  const std::vector<std::uint32_t> h5 = {5};
  const auto d = exact_robust_reachability(m, {false, false, false, true}, h5, Quantifier::Min);
  EXPECT_EQ(d.values[0][2].text, "0");
  EXPECT_EQ(d.values[0][3].text, "1");
}

namespace {

// A random feasible interval model: per row a random rational point distribution, widened by
// random amounts (sometimes zero width, sometimes lower bound 0).
IntervalModel random_model(std::mt19937& rng, ModelType type, std::uint32_t n, int max_choices,
                           int max_succ) {
  IntervalModelBuilder b(type);
  for (std::uint32_t s = 0; s < n; ++s) b.add_state(numbered("s", s));
  std::uniform_int_distribution<int> den_dist(1, 12);
  for (std::uint32_t s = 0; s < n; ++s) {
    const int choices = type == ModelType::Idtmc ? 1 : std::uniform_int_distribution<int>(1, max_choices)(rng);
    if (rng() % 7 == 0) continue;  // a deadlock now and then
    for (int c = 0; c < choices; ++c) {
      const int d = std::uniform_int_distribution<int>(1, std::min<int>(max_succ, static_cast<int>(n)))(rng);
      std::vector<std::uint32_t> targets(n);
      for (std::uint32_t i = 0; i < n; ++i) targets[i] = i;
      std::shuffle(targets.begin(), targets.end(), rng);
      targets.resize(static_cast<std::size_t>(d));
      const int den = den_dist(rng) * d;
      // Split den into d non-negative integer parts.
      std::vector<int> parts(static_cast<std::size_t>(d), 0);
      for (int u = 0; u < den; ++u) parts[rng() % static_cast<unsigned>(d)]++;
      for (int k = 0; k < d; ++k) {
        const int p = parts[static_cast<std::size_t>(k)];
        const int down = rng() % 3 == 0 ? 0 : static_cast<int>(rng() % static_cast<unsigned>(p + 1));
        const int up = rng() % 3 == 0 ? 0 : static_cast<int>(rng() % static_cast<unsigned>(den - p + 1));
        std::string lo = std::to_string(p - down);
        lo += '/';
        lo += std::to_string(den);
        std::string hi = std::to_string(p + up);
        hi += '/';
        hi += std::to_string(den);
        b.add_transition(ModelState(s), numbered("c", static_cast<std::uint64_t>(c)), ModelState(targets[static_cast<std::size_t>(k)]),
                         num(lo), num(hi));
      }
    }
  }
  auto r = b.build();
  EXPECT_TRUE(r.model) << (r.problems.empty() ? "" : r.problems[0].message);
  return std::move(*r.model);
}

std::vector<bool> random_goal(std::mt19937& rng, std::uint32_t n) {
  std::vector<bool> goal(n);
  for (std::uint32_t s = 0; s < n; ++s) goal[s] = rng() % 4 == 0;
  goal[rng() % n] = true;
  return goal;
}

// All vertices of {p : lo ≤ p ≤ hi, Σp = 1}: every coordinate but one at a bound.
std::vector<std::vector<Q>> vertices(const std::vector<Q>& lo, const std::vector<Q>& hi) {
  std::vector<std::vector<Q>> out;
  const std::size_t d = lo.size();
  for (std::size_t free = 0; free < d; ++free) {
    for (std::uint32_t mask = 0; mask < (1u << (d - 1)); ++mask) {
      std::vector<Q> p(d);
      Q sum(0);
      std::size_t bit = 0;
      for (std::size_t j = 0; j < d; ++j) {
        if (j == free) continue;
        p[j] = (mask >> bit++) & 1 ? hi[j] : lo[j];
        sum += p[j];
      }
      p[free] = Q(1) - sum;
      if (p[free] >= lo[free] && p[free] <= hi[free]) out.push_back(p);
    }
  }
  return out;
}

// Oracle: backward induction where the inner optimum is the min/max over the row's VERTICES
// (a linear function attains its extremes at vertices), with no sorting or greedy.
std::vector<std::vector<Q>> vertex_oracle(const IntervalModel& m, const std::vector<bool>& goal,
                                          std::uint32_t horizon, Quantifier qf) {
  const bool nature_min = nature_minimizes(qf);
  const bool ctrl_max = controller_maximizes(qf);
  std::vector<std::vector<Q>> out;
  std::vector<Q> v(m.num_states());
  for (std::uint32_t s = 0; s < m.num_states(); ++s) v[s] = goal[s] ? Q(1) : Q(0);
  out.push_back(v);
  for (std::uint32_t h = 1; h <= horizon; ++h) {
    std::vector<Q> next = v;
    for (std::uint32_t s = 0; s < m.num_states(); ++s) {
      if (goal[s] || m.choice_begin(ModelState(s)) == m.choice_end(ModelState(s))) continue;
      bool have = false;
      Q best;
      for (std::uint32_t c = m.choice_begin(ModelState(s)); c < m.choice_end(ModelState(s)); ++c) {
        std::vector<Q> lo, hi;
        for (std::uint32_t t = m.row_begin(c); t < m.row_end(c); ++t) {
          lo.push_back(rat(m.lower(t)));
          hi.push_back(rat(m.upper(t)));
        }
        bool have_row = false;
        Q row;
        for (const auto& p : vertices(lo, hi)) {
          Q value(0);
          for (std::uint32_t t = m.row_begin(c); t < m.row_end(c); ++t)
            value += p[t - m.row_begin(c)] * v[m.target(t).index()];
          if (!have_row || (nature_min ? value < row : row < value)) row = value;
          have_row = true;
        }
        EXPECT_TRUE(have_row);
        if (!have || (ctrl_max ? best < row : row < best)) best = row;
        have = true;
      }
      next[s] = best;
    }
    v = next;
    out.push_back(v);
  }
  return out;
}

}  // namespace

TEST(RobustReachability, FastIsSoundAndTightOnRandomModels) {
  std::mt19937 rng(20260613);
  const std::vector<std::uint32_t> hs = {0, 1, 2, 3, 5, 8};
  int checked = 0;
  for (int trial = 0; trial < 3000; ++trial) {
    const bool mdp = trial % 2 == 1;
    const std::uint32_t n = 2 + rng() % 7;
    const IntervalModel m = random_model(rng, mdp ? ModelType::Imdp : ModelType::Idtmc, n, 3, 5);
    const auto goal = random_goal(rng, n);
    const std::vector<Quantifier> qs = mdp ? std::vector<Quantifier>{Quantifier::MaxMin, Quantifier::MaxMax,
                                                                     Quantifier::MinMin, Quantifier::MinMax}
                                           : std::vector<Quantifier>{Quantifier::Min, Quantifier::Max};
    for (Quantifier qf : qs) {
      const auto fast = robust_reachability(m, goal, hs, {qf, false});
      const auto exact = exact_robust_reachability(m, goal, hs, qf);
      for (std::size_t i = 0; i < hs.size(); ++i) {
        for (std::uint32_t s = 0; s < n; ++s) {
          const ExactNumber& e = exact.values[i][s];
          const double f = fast.values[i][s];
          ASSERT_LE(compare_exact(exact_from_double(f), e), 0)
              << "fast " << f << " above exact " << e.text << " (trial " << trial << ", K=" << hs[i]
              << ", state " << s << ", " << to_string(qf) << ")";
          ASSERT_NEAR(f, e.down, 1e-12);
          ++checked;
        }
      }
    }
  }
  EXPECT_GT(checked, 100000);
}

TEST(RobustReachability, ExactEqualsVertexBruteForce) {
  std::mt19937 rng(7);
  for (int trial = 0; trial < 300; ++trial) {
    const bool mdp = trial % 2 == 1;
    const std::uint32_t n = 2 + rng() % 4;
    const IntervalModel m = random_model(rng, mdp ? ModelType::Imdp : ModelType::Idtmc, n, 3, 4);
    const auto goal = random_goal(rng, n);
    const std::vector<std::uint32_t> hs = {0, 1, 2, 3, 4};
    for (Quantifier qf : mdp ? std::vector<Quantifier>{Quantifier::MaxMin, Quantifier::MinMax}
                             : std::vector<Quantifier>{Quantifier::Min, Quantifier::Max}) {
      const auto exact = exact_robust_reachability(m, goal, hs, qf);
      const auto oracle = vertex_oracle(m, goal, 4, qf);
      for (std::size_t i = 0; i < hs.size(); ++i)
        for (std::uint32_t s = 0; s < n; ++s)
          ASSERT_EQ(rat(exact.values[i][s]), oracle[hs[i]][s])
              << "trial " << trial << " K=" << hs[i] << " state " << s << " " << to_string(qf);
    }
  }
}

TEST(RobustReachability, ForwardEnumerationOfNatureStrategies) {
  // Independent of backward induction altogether: enumerate every time-dependent choice of vertex
  // per (time, state) for horizon 2 and propagate the distribution forward; the minimum over all
  // of them equals the exact robust value from the initial state.
  std::mt19937 rng(99);
  for (int trial = 0; trial < 40; ++trial) {
    const std::uint32_t n = 3;
    const IntervalModel m = random_model(rng, ModelType::Idtmc, n, 1, 3);
    const auto goal = random_goal(rng, n);
    std::vector<std::vector<std::vector<Q>>> verts(n);
    for (std::uint32_t s = 0; s < n; ++s) {
      const std::uint32_t c0 = m.choice_begin(ModelState(s));
      if (c0 == m.choice_end(ModelState(s))) continue;
      std::vector<Q> lo, hi;
      for (std::uint32_t t = m.row_begin(c0); t < m.row_end(c0); ++t) {
        lo.push_back(rat(m.lower(t)));
        hi.push_back(rat(m.upper(t)));
      }
      verts[s] = vertices(lo, hi);
    }
    const std::uint32_t K = 2;
    std::vector<std::size_t> pick(static_cast<std::size_t>(K) * n, 0);
    bool have = false;
    Q best;
    std::function<void(std::size_t)> rec = [&](std::size_t slot) {
      if (slot == pick.size()) {
        // Forward: mass on non-goal states, absorbed mass counted once reached.
        std::vector<Q> dist(n, Q(0));
        dist[0] = Q(1);
        Q reached = goal[0] ? Q(1) : Q(0);
        if (goal[0]) dist[0] = Q(0);
        for (std::uint32_t t = 0; t < K; ++t) {
          std::vector<Q> nd(n, Q(0));
          for (std::uint32_t s = 0; s < n; ++s) {
            if (dist[s] == Q(0)) continue;
            if (verts[s].empty()) continue;  // deadlock: never reaches the goal
            const auto& p = verts[s][pick[t * n + s]];
            const std::uint32_t c0 = m.choice_begin(ModelState(s));
            for (std::uint32_t e = m.row_begin(c0); e < m.row_end(c0); ++e)
              nd[m.target(e).index()] += dist[s] * p[e - m.row_begin(c0)];
          }
          for (std::uint32_t s = 0; s < n; ++s)
            if (goal[s]) {
              reached += nd[s];
              nd[s] = Q(0);
            }
          dist = nd;
        }
        if (!have || reached < best) best = reached;
        have = true;
        return;
      }
      const std::size_t s = slot % n;
      const std::size_t options = verts[s].empty() ? 1 : verts[s].size();
      for (std::size_t k = 0; k < options; ++k) {
        pick[slot] = k;
        rec(slot + 1);
      }
    };
    rec(0);
    const std::vector<std::uint32_t> hs = {K};
    const auto exact = exact_robust_reachability(m, goal, hs, Quantifier::Min);
    EXPECT_EQ(rat(exact.values[0][0]), best) << "trial " << trial;
  }
}

TEST(RobustReachability, RobustBelowNominalBelowCooperative) {
  // Any point distribution inside the intervals (here: the one the random model was built around
  // is not kept, so take the greedy "middle": lo + share of the free mass proportional to width)
  // gives a value between the min and the max.
  std::mt19937 rng(4242);
  for (int trial = 0; trial < 300; ++trial) {
    const std::uint32_t n = 2 + rng() % 6;
    const IntervalModel m = random_model(rng, ModelType::Idtmc, n, 1, 4);
    const auto goal = random_goal(rng, n);
    const std::uint32_t K = 1 + rng() % 6;
    const std::vector<std::uint32_t> hs = {K};
    // Nominal chain: p_j = lo_j + (hi_j − lo_j) · free / Σ widths (exactly feasible).
    std::vector<Q> v(n);
    for (std::uint32_t s = 0; s < n; ++s) v[s] = goal[s] ? Q(1) : Q(0);
    for (std::uint32_t h = 0; h < K; ++h) {
      std::vector<Q> nv = v;
      for (std::uint32_t s = 0; s < n; ++s) {
        const std::uint32_t c0 = m.choice_begin(ModelState(s));
        if (goal[s] || c0 == m.choice_end(ModelState(s))) continue;
        Q free(1), width(0);
        for (std::uint32_t t = m.row_begin(c0); t < m.row_end(c0); ++t) {
          free -= rat(m.lower(t));
          width += rat(m.upper(t)) - rat(m.lower(t));
        }
        Q value(0);
        for (std::uint32_t t = m.row_begin(c0); t < m.row_end(c0); ++t) {
          Q p = rat(m.lower(t));
          if (width != Q(0)) p += (rat(m.upper(t)) - rat(m.lower(t))) * free / width;
          value += p * v[m.target(t).index()];
        }
        nv[s] = value;
      }
      v = nv;
    }
    const auto lo = exact_robust_reachability(m, goal, hs, Quantifier::Min);
    const auto hi = exact_robust_reachability(m, goal, hs, Quantifier::Max);
    const auto fast_lo = robust_reachability(m, goal, hs, {Quantifier::Min, false});
    for (std::uint32_t s = 0; s < n; ++s) {
      EXPECT_LE(rat(lo.values[0][s]), v[s]);
      EXPECT_LE(v[s], rat(hi.values[0][s]));
      EXPECT_LE(Q(fast_lo.values[0][s]), v[s]);
    }
  }
}
