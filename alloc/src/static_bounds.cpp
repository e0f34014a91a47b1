// Static lower bounds from every start cell, through verify::bound_product and
// verify::static_lower_bound (π^ε only), and their bound-certificate entries.
#include "static_bounds.hpp"

#include <stdexcept>

#include "twtlkit/verify/exact_number.hpp"
#include "twtlkit/verify/product_interval.hpp"
#include "twtlkit/verify/rederive.hpp"

namespace twtlkit::alloc {

EveryStartBounds static_bounds_from_every_start(const mdp::LabeledMdp& mdp,
                                                const automata::Dfa& dfa, std::uint64_t horizon,
                                                bool keep_model) {
  if (horizon > 0xFFFFFFFFull) throw std::invalid_argument("static bounds: horizon too large");
  std::vector<mdp::MdpState> starts;
  starts.reserve(mdp.num_states());
  for (std::uint32_t s = 0; s < mdp.num_states(); ++s) starts.emplace_back(s);
  // The same product and π^ε as `twtlkit bound --from all` (and the audit's re-derivation).
  verify::BoundProduct bp = verify::bound_product(mdp, dfa, nullptr, starts);
  verify::StaticBoundOptions options;
  options.pi_eps = true;
  options.robust_optimal = false;  // the loop uses π^ε (Alg. 2); robust-optimal is `twtlkit bound`'s
  options.keep_models = keep_model;
  // ε_i as the scenario states it (0.2 → 1/5), as `bound` takes it: the double's binary expansion
  // can be slightly below the stated decimal (0.3), which would make the intervals too tight.
  verify::StaticBound bound = verify::static_lower_bound(
      bp.product, mdp, bp.pi_eps, verify::exact_epsilon(mdp.epsilon_estimate()),
      static_cast<std::uint32_t>(horizon), starts, options);
  return EveryStartBounds{std::move(bp.product), std::move(bp.pi_eps), std::move(bound)};
}

std::vector<double> bound_per_state(const EveryStartBounds& b) {
  std::vector<double> out(b.product.num_mdp_states(), 0.0);
  for (const verify::StartBound& sb : b.bound.starts) out.at(sb.start.index()) = sb.pi_eps;
  return out;
}

std::vector<std::string> claim_initial_per_state(const EveryStartBounds& b,
                                                 const mdp::LabeledMdp& mdp) {
  std::vector<std::string> out(b.product.num_mdp_states());
  for (const verify::StartBound& sb : b.bound.starts)
    out.at(sb.start.index()) = verify::product_state_name(b.product, mdp, sb.initial);
  return out;
}

verify::BoundEntry static_bound_entry(const EveryStartBounds& b, const mdp::GridModel& grid,
                                      const std::string& robot, const std::string& task,
                                      const std::string& formula) {
  if (!b.bound.dtmc) throw std::logic_error("static_bound_entry: the interval model was not kept");
  const verify::ProductIntervalModel& m = *b.bound.dtmc;
  verify::BoundEntry e;
  e.robot = robot;
  e.task = task;
  e.formula = formula;
  e.policy = "pi-eps";
  e.epsilon = b.bound.epsilon.text;
  e.horizon = b.bound.horizon;
  e.quantifier = verify::Quantifier::Min;
  e.model = &m.model;
  e.goal = &m.goal;
  verify::BoundDerivation d;
  d.pi_eps_on = verify::PiEpsOn::Normal;
  for (const verify::StartBound& sb : b.bound.starts) {
    const mdp::Cell cell = grid.cell_of.at(sb.start.index());
    d.start_cells.push_back(cell);
    // The claim is the very double the loop uses (exact_from_double is exact), so the audit's
    // L ≤ claim holds with equality for every static L.
    e.claims.push_back(
        {m.state(sb.initial), mdp::to_string(cell), verify::exact_from_double(sb.pi_eps)});
  }
  e.derivation = std::move(d);
  return e;
}

bool same_model(const verify::BoundEntry& a, const verify::BoundEntry& b) {
  if (!a.model || !a.goal || !b.model || !b.goal) return false;
  if (a.horizon != b.horizon || a.epsilon != b.epsilon || a.quantifier != b.quantifier)
    return false;
  return !verify::first_model_difference(*a.model, *a.goal, *b.model, *b.goal).has_value();
}

void refer_to_model(verify::BoundEntry& e, const verify::BoundEntry& owner,
                    std::size_t owner_index) {
  if (!e.model || !owner.model || !owner.goal)
    throw std::logic_error("refer_to_model: an entry without a model");
  for (verify::BoundClaim& c : e.claims) {
    const auto s = owner.model->find_state(e.model->state_name(c.initial));
    if (!s)
      throw std::logic_error("refer_to_model: state '" + e.model->state_name(c.initial) +
                             "' is not in the referenced model");
    c.initial = *s;
  }
  e.model = owner.model;
  e.goal = owner.goal;
  e.model_ref = owner_index;
}

}  // namespace twtlkit::alloc
