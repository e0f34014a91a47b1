// Static lower bounds from every start cell, through verify::static_lower_bound (π^ε only).
#include "static_bounds.hpp"

#include <stdexcept>

#include "twtlkit/verify/exact_number.hpp"
#include "twtlkit/verify/static_bound.hpp"

namespace twtlkit::alloc {

std::vector<double> static_bounds_from_every_start(const mdp::ProductMdp& product,
                                                   const mdp::LabeledMdp& mdp,
                                                   const mdp::Policy& policy,
                                                   std::uint64_t horizon) {
  if (horizon > 0xFFFFFFFFull) throw std::invalid_argument("static bounds: horizon too large");
  std::vector<mdp::MdpState> starts;
  for (std::uint32_t s = 0; s < product.num_mdp_states(); ++s)
    if (product.initial_state(mdp::MdpState(s)).valid()) starts.emplace_back(s);
  verify::StaticBoundOptions options;
  options.pi_eps = true;
  options.robust_optimal = false;  // the loop uses π^ε (Alg. 2); robust-optimal is `twtlkit bound`'s
  const verify::StaticBound b = verify::static_lower_bound(
      product, mdp, policy, verify::exact_from_double(product.epsilon_estimate()),
      static_cast<std::uint32_t>(horizon), starts, options);
  std::vector<double> out(product.num_mdp_states(), 0.0);
  for (const verify::StartBound& sb : b.starts) out[sb.start.index()] = sb.pi_eps;
  return out;
}

}  // namespace twtlkit::alloc
