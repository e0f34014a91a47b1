// The simulator: samples the true dynamics with a robot's own random stream.
#include "twtlkit/mdp/simulator.hpp"

#include <stdexcept>
#include <string>

namespace twtlkit::mdp {

StepOutcome simulate_choice(const World& world, Choice choice, Rng& rng) {
  const double u = uniform01(rng);
  const std::size_t k = world.dynamics->sample(*world.mdp, choice, u);
  return {world.mdp->successors(choice)[k], world.mdp->reward(choice)};
}

StepOutcome simulate_step(const World& world, MdpState state, Action action, Rng& rng) {
  const Choice c = world.mdp->find_choice(state, action);
  if (!c.valid()) {
    const auto& names = world.mdp->action_names();
    const std::string action_name =
        action.index() < names.size() ? names[action.index()] : std::to_string(action.value());
    const std::string state_name = world.mdp->state_name(state).empty()
                                       ? std::to_string(state.value())
                                       : world.mdp->state_name(state);
    throw std::invalid_argument("simulate_step: action " + action_name +
                                " is not enabled at state " + state_name);
  }
  return simulate_choice(world, c, rng);
}

ProductStepOutcome simulate_product_choice(const World& world, const ProductMdp& product,
                                           ProductChoice choice, Rng& rng) {
  const Choice c = product.mdp_choice(choice);
  if (!c.valid())
    throw std::invalid_argument("simulate_product_choice: product state " +
                                std::to_string(product.state_of(choice).value()) +
                                " is absorbing; it has no move to simulate");
  const double u = uniform01(rng);
  const std::size_t k = world.dynamics->sample(*world.mdp, c, u);
  return {product.successors(choice)[k], world.mdp->successors(c)[k], world.mdp->reward(c)};
}

}  // namespace twtlkit::mdp
