// Certificates: every produced certificate audits as valid; single-field mutations are accepted or
// rejected exactly as an independent oracle (Boost.Multiprecision rationals) says.
#include <gtest/gtest.h>

#include <boost/multiprecision/cpp_int.hpp>
#include <nlohmann/json.hpp>
#include <functional>
#include <sstream>

#include "twtlkit/alloc/certificate.hpp"
#include "twtlkit/alloc/generate.hpp"
#include "twtlkit/alloc/instance_io.hpp"
#include "twtlkit/alloc/solve.hpp"
#include "twtlkit/verify/confidence.hpp"
#include "support/oracle_rational.hpp"

namespace {

using namespace twtlkit::alloc;
using R = boost::multiprecision::cpp_rational;
using I = boost::multiprecision::cpp_int;
using J = nlohmann::ordered_json;

R rat(const std::string& s) { return twtlkit::test::oracle_rational(s); }

std::string text_of(const J& j) { return j.is_string() ? j.get<std::string>() : j.dump(); }

// Independent validity oracle for the fields the mutations touch.
double rat_double(const J& j) { return static_cast<double>(rat(text_of(j))); }

bool oracle_valid(const J& c) {
  const std::size_t k_count = c["tasks"].size(), n = c["robots"].size();
  for (const auto& t : c["tasks"]) {
    const R th = rat(text_of(t["threshold"]));
    if (th < 0 || th >= 1) return false;
  }
  R objective = 0;
  for (std::size_t i = 0; i < n; ++i) {
    R sum = 0;
    for (std::size_t k = 0; k <= k_count; ++k) {
      const R a = rat(text_of(c["allocation"][i][k]));
      if (a < 0) return false;
      sum += a;
      objective += a * rat(text_of(c["value"][i][k]));
    }
    if (sum != 1) return false;
    for (std::size_t k = 0; k < k_count; ++k) {
      const R l = rat(text_of(c["lower_bound"][i][k]));
      if (l < 0 || l > 1) return false;
    }
  }
  if (objective != rat(text_of(c["objective"]))) return false;
  if (c["solver"]["upper_bound"].is_number() &&
      c["solver"]["upper_bound"].get<double>() < static_cast<double>(objective) - 1e-6)
    return false;
  for (std::size_t k = 0; k < k_count; ++k) {
    R prod = 1;
    for (std::size_t i = 0; i < n; ++i)
      prod *= 1 - rat(text_of(c["allocation"][i][k])) * rat(text_of(c["lower_bound"][i][k]));
    if (1 - prod < rat(text_of(c["tasks"][k]["threshold"]))) return false;
  }
  if (c.contains("provenance")) {
    for (std::size_t i = 0; i < n; ++i)
      for (std::size_t k = 0; k < k_count; ++k) {
        const J& p = c["provenance"][i][k];
        if (p.is_null() || p["kind"] != "adaptive") continue;
        // Wilson: b ≤ W ⇔ A ≥ 0 ∧ c·D ≤ A² (A = s + c/2 − b(n + c), D = s f / n + c/4).
        const R b = rat(text_of(c["lower_bound"][i][k]));
        const R z = rat(text_of(p["z"]));
        const R nn(p["n"].get<std::uint64_t>()), s(p["n_success"].get<std::uint64_t>());
        if (s > nn) return false;
        if (nn == 0) {
          if (b > 0) return false;
          continue;
        }
        const R cc = z * z, d = s * (nn - s) / nn + cc / 4, a = s + cc / 2 - b * (nn + cc);
        if (a < 0 || cc * d > a * a) return false;
      }
  }
  return true;
}

AllocationProblem with_adaptive_bounds(AllocationProblem p, std::uint64_t seed) {
  p.provenance.clear();
  for (std::size_t e = 0; e < p.lower_bound.size(); ++e) {
    const std::uint64_t n = 200 + (seed * 31 + e * 17) % 300;
    const std::uint64_t s = n * (7 + (e % 3)) / 10;
    const double w = twtlkit::verify::wilson_lower_sound(n, s, 2.58);
    p.lower_bound[e] = ExactValue{w, twtlkit::verify::exact_decimal(w)};
    AdaptiveProvenance a;
    a.n = n;
    a.n_success = s;
    a.z = "2.58";
    p.provenance.push_back(a);
  }
  return p;
}

SolveOptions mode(Mode m) {
  SolveOptions o;
  o.mode = m;
  o.time_limit = 10;
  o.gap = 1e-6;
  return o;
}

TEST(Certificate, EveryProducedCertificateAudits) {
  std::vector<AllocationProblem> problems;
  problems.push_back(case2_instance(1, 11));
  problems.push_back(with_adaptive_bounds(case2_instance(1, 12), 3));
  RandomInstanceOptions o;
  o.robots = 5;
  o.tasks = 2;
  o.seed = 77;
  problems.push_back(random_instance(o));
  int audited = 0;
  for (const auto& p : problems) {
    for (Mode m : {Mode::Stochastic, Mode::Deterministic, Mode::Global}) {
      const auto r = solve_allocation(p, mode(m));
      if (r.status != SolveStatus::Optimal && r.status != SolveStatus::Feasible) continue;
      const std::string cert = write_allocation_certificate(p, r, {"x.json", ""});
      const auto report = audit_allocation_certificate(cert, ".");
      EXPECT_TRUE(report.valid) << p.name << " " << to_string(m) << ": "
                                << (report.findings.empty() ? std::string() : report.findings[0]);
      EXPECT_FALSE(report.malformed);
      EXPECT_TRUE(oracle_valid(J::parse(cert)));
      ++audited;
    }
  }
  EXPECT_GE(audited, 7);
}

TEST(Certificate, SingleFieldMutationsAreCaughtExactlyWhenTheyBreakAConstraint) {
  const auto p = with_adaptive_bounds(case2_instance(1, 5), 9);
  const auto r = solve_allocation(p, mode(Mode::Stochastic));
  ASSERT_EQ(r.status, SolveStatus::Feasible);
  const J base = J::parse(write_allocation_certificate(p, r));
  ASSERT_TRUE(oracle_valid(base));
  const std::size_t n = p.num_robots(), k_count = p.num_tasks();
  std::vector<std::pair<std::string, J>> mutants;
  const auto add = [&](std::string what, const std::function<void(J&)>& f) {
    J c = base;
    f(c);
    mutants.emplace_back(std::move(what), std::move(c));
  };
  const auto shift = [](J& cell, const R& delta) {
    const R v = rat(text_of(cell)) + delta;
    std::ostringstream out;
    out << boost::multiprecision::numerator(v) << "/" << boost::multiprecision::denominator(v);
    cell = out.str();
  };
  for (std::size_t i = 0; i < n; ++i) {
    for (std::size_t k = 0; k <= k_count; ++k) {
      add("alloc+1e-30 " + std::to_string(i) + "," + std::to_string(k),
          [&](J& c) { shift(c["allocation"][i][k], R(1, I("1000000000000000000000000000000"))); });
      if (k < k_count) {
        // Move mass between a task and the virtual task (keeps the row sum): breaks (4) only if tight.
        add("task->virtual " + std::to_string(i) + "," + std::to_string(k), [&](J& c) {
          const R a = rat(text_of(c["allocation"][i][k]));
          const R d = a / 10 + R(1, 1000000);
          shift(c["allocation"][i][k], -d);
          shift(c["allocation"][i][k_count], d);
        });
        add("lower_bound-0.01 " + std::to_string(i) + "," + std::to_string(k),
            [&](J& c) { shift(c["lower_bound"][i][k], R(-1, 100)); });
        add("lower_bound+1e-12 " + std::to_string(i) + "," + std::to_string(k),
            [&](J& c) { shift(c["lower_bound"][i][k], R(1, I("1000000000000"))); });
        add("n_success-1 " + std::to_string(i) + "," + std::to_string(k),
            [&](J& c) { c["provenance"][i][k]["n_success"] = c["provenance"][i][k]["n_success"].get<std::uint64_t>() - 1; });
        add("z+0.01 " + std::to_string(i) + "," + std::to_string(k), [&](J& c) { c["provenance"][i][k]["z"] = "2.59"; });
      }
    }
  }
  for (std::size_t k = 0; k < k_count; ++k) {
    add("threshold+1e-9 " + std::to_string(k), [&](J& c) { shift(c["tasks"][k]["threshold"], R(1, 1000000000)); });
    add("threshold+0.05 " + std::to_string(k), [&](J& c) { shift(c["tasks"][k]["threshold"], R(5, 100)); });
    add("threshold-0.05 " + std::to_string(k), [&](J& c) { shift(c["tasks"][k]["threshold"], R(-5, 100)); });
    add("threshold=1 " + std::to_string(k), [&](J& c) { c["tasks"][k]["threshold"] = "1"; });
  }
  add("upper_bound below objective", [&](J& c) { c["solver"]["upper_bound"] = rat_double(c["objective"]) - 0.5; });
  add("objective+1e-20", [&](J& c) { shift(c["objective"], R(1, I("100000000000000000000"))); });
  add("negative entry", [&](J& c) {
    shift(c["allocation"][0][0], R(-2));
    shift(c["allocation"][0][k_count], R(2));
  });
  int caught = 0, accepted = 0;
  for (const auto& [what, c] : mutants) {
    const bool expect = oracle_valid(c);
    const auto report = audit_allocation_certificate(c.dump(2), ".");
    EXPECT_FALSE(report.malformed) << what;
    EXPECT_EQ(report.valid, expect) << what << ": " << (report.findings.empty() ? "" : report.findings[0]);
    (expect ? accepted : caught) += 1;
  }
  // Both kinds occur (the test can fail either way).
  EXPECT_GT(caught, 50);
  EXPECT_GT(accepted, 5);
}

TEST(Certificate, MalformedCertificatesAreReportedAsSuch) {
  EXPECT_TRUE(audit_allocation_certificate("{", ".").malformed);
  EXPECT_TRUE(audit_allocation_certificate("{\"kind\": \"bound-certificate\"}", ".").malformed);
  const auto p = case2_instance(1, 2);
  const auto r = solve_allocation(p, mode(Mode::Deterministic));
  ASSERT_EQ(r.status, SolveStatus::Optimal);
  J c = J::parse(write_allocation_certificate(p, r));
  c["allocation"][0].erase(0);
  EXPECT_TRUE(audit_allocation_certificate(c.dump(), ".").malformed);
  c = J::parse(write_allocation_certificate(p, r));
  c["lower_bound"][1][1] = "abc";
  const auto bad = audit_allocation_certificate(c.dump(), ".", "c.json");
  EXPECT_TRUE(bad.malformed);
  ASSERT_FALSE(bad.diagnostics.empty());
  EXPECT_NE(bad.diagnostics[0].message.find("lower_bound[1][1]"), std::string::npos);
}

TEST(Certificate, StaticProvenanceWithoutCertificateIsNotedNotTrusted) {
  auto p = case2_instance(1, 4);
  p.provenance.assign(p.lower_bound.size(), StaticProvenance{});
  const auto r = solve_allocation(p, mode(Mode::Deterministic));
  const auto report = audit_allocation_certificate(write_allocation_certificate(p, r), ".");
  EXPECT_TRUE(report.valid);
  EXPECT_EQ(report.static_checked, 0u);
  EXPECT_FALSE(report.notes.empty());
  // A referenced file that does not exist makes the certificate invalid.
  p.provenance[0] = StaticProvenance{"no-such-file.json", "", "", "", ""};
  const auto missing = audit_allocation_certificate(write_allocation_certificate(p, r), "/nonexistent");
  EXPECT_FALSE(missing.valid);
  EXPECT_NE(missing.findings[0].find("cannot read bound certificate"), std::string::npos);
}

}  // namespace

namespace {

// P(X ≥ s) for X ~ Binomial(n, b), exactly.
R binomial_tail(std::uint64_t n, std::uint64_t s, const R& b) {
  R sum = 0;
  for (std::uint64_t j = s; j <= n; ++j) {
    I c = 1;
    for (std::uint64_t t = 0; t < j; ++t) c = c * (n - t) / (t + 1);
    R term = R(c);
    for (std::uint64_t t = 0; t < j; ++t) term *= b;
    for (std::uint64_t t = j; t < n; ++t) term *= 1 - b;
    sum += term;
  }
  return sum;
}

// Issue 12 (--confidence anytime): the audit checks an anytime Clopper–Pearson entry at the spent
// level α_n = α·6/(π²n²), not at α; the oracle checks the bounds with π < 355/113 (conservative).
TEST(Certificate, AnytimeClopperPearsonProvenanceIsCheckedAtTheSpentLevel) {
  AllocationProblem p = case2_instance(1, 5);
  for (Task& t : p.tasks) t.threshold = ExactValue{0.3, "0.3"};  // reachable with these bounds
  p.provenance.clear();
  for (std::size_t e = 0; e < p.lower_bound.size(); ++e) {
    const std::uint64_t n = 20 + e % 15, s = n * 3 / 4;
    const double b = twtlkit::verify::anytime_clopper_pearson_lower_sound(n, s, 0.01);
    p.lower_bound[e] = ExactValue{b, twtlkit::verify::exact_decimal(b)};
    const R pi_up(355, 113);
    EXPECT_LE(binomial_tail(n, s, rat(p.lower_bound[e].text)) * pi_up * pi_up * R(n * n),
              R(6) * R(1, 100))
        << e;
    AdaptiveProvenance a;
    a.n = n;
    a.n_success = s;
    a.method = ConfidenceMethod::AnytimeClopperPearson;
    a.alpha = "0.01";
    p.provenance.push_back(a);
  }
  const auto read = read_instance(write_instance(p), "x.json");
  ASSERT_TRUE(read.problem);
  const auto& a0 = std::get<AdaptiveProvenance>(read.problem->provenance.at(0));
  EXPECT_EQ(a0.method, ConfidenceMethod::AnytimeClopperPearson);
  EXPECT_EQ(a0.alpha, "0.01");

  const auto r = solve_allocation(p, mode(Mode::Stochastic));
  ASSERT_TRUE(r.status == SolveStatus::Feasible || r.status == SolveStatus::Optimal);
  J cert = J::parse(write_allocation_certificate(p, r));
  EXPECT_TRUE(audit_allocation_certificate(cert.dump(), ".").valid);
  EXPECT_EQ(cert["provenance"][0][0]["method"], "anytime-clopper-pearson");
  // Raised to the plain Clopper–Pearson bound at α (valid at one n, not for every n): rejected as
  // anytime, accepted once the provenance says clopper-pearson. (4) still holds either way.
  const std::uint64_t n = 20, s = 15;
  const std::string plain =
      twtlkit::verify::exact_decimal(twtlkit::verify::clopper_pearson_lower_sound(n, s, 0.01));
  cert["lower_bound"][0][0] = plain;
  const auto rejected = audit_allocation_certificate(cert.dump(), ".");
  EXPECT_FALSE(rejected.valid);
  ASSERT_FALSE(rejected.findings.empty());
  EXPECT_NE(rejected.findings[0].find("anytime Clopper-Pearson (alpha = 0.01)"), std::string::npos)
      << rejected.findings[0];
  cert["provenance"][0][0]["method"] = "clopper-pearson";
  EXPECT_TRUE(audit_allocation_certificate(cert.dump(), ".").valid);
}

}  // namespace
