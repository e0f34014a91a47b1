// Static lower bounds from every start cell, through verify's robust reachability.
#include "static_bounds.hpp"

#include <algorithm>
#include <stdexcept>
#include <string>

#include "twtlkit/verify/exact_number.hpp"
#include "twtlkit/verify/interval_model.hpp"
#include "twtlkit/verify/robust_reachability.hpp"

namespace twtlkit::alloc {

std::vector<double> static_bounds_from_every_start(const mdp::ProductMdp& product,
                                                   const mdp::Policy& policy,
                                                   std::uint64_t horizon) {
  if (horizon > 0xFFFFFFFFull) throw std::invalid_argument("static bounds: horizon too large");
  verify::IntervalModelBuilder b(verify::ModelType::Idtmc);
  b.reserve(product.num_states(), product.num_transitions());
  for (std::uint32_t p = 0; p < product.num_states(); ++p) (void)b.add_state("p" + std::to_string(p));
  const verify::ExactNumber zero = verify::exact_from_double(0.0);
  const verify::ExactNumber one = verify::exact_from_double(1.0);
  const verify::ExactNumber eps = verify::exact_from_double(product.epsilon_estimate());
  const verify::ExactNumber one_minus_eps = verify::exact_sub(one, eps);
  const std::uint32_t action = b.action("");
  const std::uint32_t id1 = b.value(one);
  std::vector<bool> goal(product.num_states(), false);
  for (std::uint32_t pi = 0; pi < product.num_states(); ++pi) {
    const mdp::ProductState p(pi);
    goal[pi] = product.accepting(p);
    const verify::ModelState from(pi);
    const mdp::ProductChoice c = policy.at(p);
    if (!product.mdp_choice(c).valid()) {  // absorbing self-loop
      b.add_transition(from, action, from, id1, id1);
      continue;
    }
    const auto succ = product.successors(c);
    const std::size_t n_intended = product.intended(c).size();
    // Several MDP successors can map to the same product state (all rejected ones go to the
    // shared rejected state): their probabilities add up, so the merged interval is [Σ lo, Σ hi].
    // Only the three endpoint kinds 0, ε_i and 1 − ε_i (or 1) occur, so count them per target.
    struct Merged {
      mdp::ProductState to;
      std::uint32_t lo_hi = 0;   // number of [1 − ε_i, 1] entries
      std::uint32_t lo0_hi1 = 0; // number of [0, 1] entries
      std::uint32_t lo0_eps = 0; // number of [0, ε_i] entries
    };
    std::vector<Merged> merged;
    for (std::size_t k = 0; k < succ.size(); ++k) {
      auto it = std::find_if(merged.begin(), merged.end(),
                             [&](const Merged& m) { return m.to == succ[k]; });
      if (it == merged.end()) it = merged.insert(merged.end(), Merged{succ[k]});
      if (k < n_intended) (n_intended == 1 ? it->lo_hi : it->lo0_hi1)++;
      else it->lo0_eps++;
    }
    for (const Merged& m : merged) {
      verify::ExactNumber lo = zero, hi = zero;
      for (std::uint32_t j = 0; j < m.lo_hi; ++j) lo = verify::exact_add(lo, one_minus_eps);
      for (std::uint32_t j = 0; j < m.lo0_eps; ++j) hi = verify::exact_add(hi, eps);
      if (m.lo_hi + m.lo0_hi1 > 0 || verify::compare_exact(hi, one) > 0) hi = one;
      b.add_transition(from, "", verify::ModelState(m.to.value()), lo, hi);
    }
  }
  verify::BuildResult built = b.build();
  if (!built.model)
    throw std::logic_error("static bounds: interval model rejected: " +
                           (built.problems.empty() ? std::string("?") : built.problems[0].message));
  const std::uint32_t h = static_cast<std::uint32_t>(horizon);
  const verify::ReachabilityResult r =
      verify::robust_reachability(*built.model, goal, std::span<const std::uint32_t>(&h, 1));
  std::vector<double> out(product.num_mdp_states(), 0.0);
  for (std::uint32_t s = 0; s < product.num_mdp_states(); ++s) {
    const mdp::ProductState p = product.initial_state(mdp::MdpState(s));
    if (p.valid()) out[s] = r.values[0][p.index()];
  }
  return out;
}

}  // namespace twtlkit::alloc
