// Static lower bounds (see static_bound.hpp).
#include "twtlkit/verify/static_bound.hpp"

#include <stdexcept>

namespace twtlkit::verify {

StaticBound static_lower_bound(const mdp::ProductMdp& product, const mdp::LabeledMdp& mdp,
                               const mdp::Policy& pi_eps, const ExactNumber& epsilon,
                               std::uint32_t horizon, std::span<const mdp::MdpState> starts,
                               const StaticBoundOptions& options) {
  StaticBound out;
  out.horizon = horizon;
  out.epsilon = epsilon;
  std::vector<mdp::ProductState> initial;
  for (auto s : starts) {
    const auto p = product.initial_state(s);
    if (!p.valid())
      throw std::invalid_argument("static_lower_bound: MDP state " + std::to_string(s.value()) +
                                  " is not an initial state of the product");
    initial.push_back(p);
    out.starts.push_back(StartBound{s, p, 0.0, 0.0});
  }
  const std::uint32_t hs[1] = {horizon};
  if (options.pi_eps) {
    ProductIntervalModel m = assumption1_dtmc(product, mdp, pi_eps, epsilon, initial);
    const auto r = robust_reachability(m.model, m.goal, hs, {Quantifier::Min, false});
    for (auto& b : out.starts) b.pi_eps = r.values[0][m.state(b.initial).index()];
    out.dtmc_states = m.model.num_states();
    out.dtmc_transitions = m.model.num_transitions();
    if (options.keep_models) out.dtmc = std::move(m);
  }
  if (options.robust_optimal) {
    ProductIntervalModel m = assumption1_mdp(product, mdp, epsilon, initial);
    const auto r = robust_reachability(m.model, m.goal, hs, {Quantifier::MaxMin, false});
    for (auto& b : out.starts) b.robust_optimal = r.values[0][m.state(b.initial).index()];
    out.imdp_states = m.model.num_states();
    out.imdp_transitions = m.model.num_transitions();
    if (options.keep_models) out.imdp = std::move(m);
  }
  return out;
}

}  // namespace twtlkit::verify
