#include "twtlkit/mdp/pi_eps.hpp"

#include <stdexcept>
#include <string>

namespace twtlkit::mdp {

Policy pi_eps_policy(const ProductMdp& product, const std::vector<std::uint32_t>& distance) {
  if (distance.size() != product.num_states())
    throw std::invalid_argument("pi_eps_policy: " + std::to_string(distance.size()) + " distances for " +
                                std::to_string(product.num_states()) + " product states");
  Policy policy;
  policy.choice.resize(product.num_states());
  for (std::uint32_t pi = 0; pi < product.num_states(); ++pi) {
    const ProductState p(pi);
    ProductChoice best = product.first_choice(p);
    std::uint32_t best_d = kInfiniteDistance;
    bool have = false;
    for (ProductChoice c = product.first_choice(p); c < product.end_choice(p); c = ProductChoice(c.value() + 1)) {
      std::uint32_t d_min = kInfiniteDistance;  // eq. 8: D_min(p, a)
      for (ProductState t : product.intended(c)) d_min = std::min(d_min, distance[t.index()]);
      // Strictly smaller only, so ties keep the lowest action index (choices are sorted by action).
      if (!have || d_min < best_d) {
        best = c;
        best_d = d_min;
        have = true;
      }
    }
    policy.choice[pi] = best;
  }
  return policy;
}

Policy pi_eps_policy(const ProductMdp& product) { return pi_eps_policy(product, distance_to_accepting(product)); }

Policy policy_from_secondary(const ProductMdp& pair, const ProductMdp& secondary_product,
                             const Policy& secondary_policy) {
  if (!pair.has_secondary())
    throw std::invalid_argument("policy_from_secondary: the pair product tracks no secondary DFA");
  if (secondary_policy.choice.size() != secondary_product.num_states())
    throw std::invalid_argument("policy_from_secondary: policy has " + std::to_string(secondary_policy.choice.size()) +
                                " entries for " + std::to_string(secondary_product.num_states()) + " states");
  Policy out;
  out.choice.resize(pair.num_states());
  for (std::uint32_t pi = 0; pi < pair.num_states(); ++pi) {
    const ProductState p(pi);
    ProductChoice chosen = pair.first_choice(p);  // self-loop for absorbing states; else lowest action
    if (!pair.absorbing(p)) {
      const DfaState q2 = pair.secondary_dfa_state(p);
      const ProductState ps = q2.valid() ? secondary_product.find_state(pair.mdp_state(p), q2) : ProductState::invalid();
      if (ps.valid() && !secondary_product.absorbing(ps)) {
        const Action a = secondary_product.action(secondary_policy.at(ps));
        bool found = false;
        for (ProductChoice c = pair.first_choice(p); c < pair.end_choice(p); c = ProductChoice(c.value() + 1))
          if (pair.action(c) == a) {
            chosen = c;
            found = true;
            break;
          }
        if (!found)
          throw std::invalid_argument("policy_from_secondary: action " + std::to_string(a.value()) +
                                      " is not enabled at pair state " + std::to_string(pi) +
                                      " (products built from different MDPs?)");
      }
    }
    out.choice[pi] = chosen;
  }
  return out;
}

}  // namespace twtlkit::mdp
