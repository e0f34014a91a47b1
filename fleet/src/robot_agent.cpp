// The robot side of the bi-level loop (paper Alg. 2).
#include "twtlkit/fleet/robot_agent.hpp"

#include <stdexcept>
#include <string>

#include "twtlkit/verify/confidence.hpp"

namespace twtlkit::fleet {

double confidence_lower_bound(std::uint64_t n, std::uint64_t n_success,
                              const ConfidenceOptions& options) {
  if (n == 0) return 0.0;
  switch (options.method) {
    case ConfidenceMethod::Wilson:
      return verify::wilson_lower_sound(n, n_success, options.z);
    case ConfidenceMethod::ClopperPearson:
      return verify::clopper_pearson_lower_sound(n, n_success, options.alpha);
    case ConfidenceMethod::AnytimeClopperPearson:
      return verify::anytime_clopper_pearson_lower_sound(n, n_success, options.alpha);
  }
  return 0.0;
}

namespace {

std::vector<std::uint32_t> actions_per_state(const mdp::LabeledMdp& m) {
  std::vector<std::uint32_t> counts(m.num_states());
  for (std::uint32_t s = 0; s < m.num_states(); ++s) counts[s] = m.num_choices(mdp::MdpState(s));
  return counts;
}

}  // namespace

RobotAgent::RobotAgent(RobotId robot, std::shared_ptr<const RobotModel> model,
                       mdp::MdpState start, AgentOptions options)
    : robot_(robot),
      model_(std::move(model)),
      options_(options),
      state_(start),
      q_(model_ && model_->grid ? QTable(actions_per_state(model_->grid->mdp))
                                : QTable(std::span<const std::uint32_t>{})) {
  if (!model_ || !model_->grid)
    throw std::invalid_argument("RobotAgent " + std::to_string(robot.value()) + ": no robot model");
  const auto& m = model_->grid->mdp;
  if (!start.valid() || start.index() >= m.num_states())
    throw std::invalid_argument("RobotAgent " + std::to_string(robot.value()) + ": start state " +
                                std::to_string(start.value()) + " outside the MDP");
  world_ = {&model_->grid->mdp, &model_->grid->truth};
  const std::size_t k_count = model_->tasks.size();
  values_.resize(k_count);
  n_.assign(k_count, std::vector<std::uint64_t>(m.num_states(), 0));
  n_s_ = n_;
  confidence_.assign(k_count, std::vector<double>(m.num_states(), 0.0));
  for (std::size_t k = 0; k < k_count; ++k) {
    const TaskModel& t = model_->tasks[k];
    if (t.static_bound.size() != m.num_states() || t.product.num_mdp_states() != m.num_states() ||
        t.policy.choice.size() != t.product.num_states() ||
        (!t.static_initial.empty() && t.static_initial.size() != m.num_states()))
      throw std::invalid_argument("RobotAgent " + std::to_string(robot.value()) + ": task " +
                                  std::to_string(k) +
                                  " has a product, policy or static bounds of the wrong size");
    values_[k].assign(t.product.num_states(), 0.0);  // Alg. 2 line 7
  }
}

RobotStats RobotAgent::stats() const {
  RobotStats out;
  out.robot = robot_;
  out.state = state_;
  out.tasks.resize(num_tasks());
  for (std::size_t k = 0; k < num_tasks(); ++k) {
    const TaskModel& t = model_->tasks[k];
    const mdp::ProductState p = t.product.initial_state(state_);
    TaskStats& ts = out.tasks[k];
    ts.value = p.valid() ? values_[k][p.index()] : 0.0;
    ts.static_bound = t.static_bound[state_.index()];
    ts.n = n_[k][state_.index()];
    ts.n_success = n_s_[k][state_.index()];
    ts.confidence_bound = confidence_[k][state_.index()];
    ts.from_data = ts.n >= options_.confidence.switch_after;
    if (options_.confidence.rule == AdaptiveRule::Max && ts.static_bound > ts.confidence_bound)
      ts.from_data = false;  // the static bound is the larger valid one: take and cite it
    ts.adaptive_bound = ts.from_data ? ts.confidence_bound : ts.static_bound;  // line 37
    if (!t.static_initial.empty()) ts.static_initial = t.static_initial[state_.index()];
  }
  out.unassigned_value = q_.max_q(state_.index());  // line 38
  return out;
}

Role RobotAgent::sample_task(const Assignment& assignment, mdp::Rng& rng) const {
  if (assignment.distribution.size() != num_tasks() + 1)
    throw std::invalid_argument("RobotAgent " + std::to_string(robot_.value()) + ": assignment has " +
                                std::to_string(assignment.distribution.size()) +
                                " entries, expected K+1 = " + std::to_string(num_tasks() + 1));
  const std::size_t k = mdp::sample_discrete(assignment.distribution, rng);
  return k == num_tasks() ? Role::virtual_task()
                          : Role::on_task(TaskId(static_cast<std::uint32_t>(k)));
}

double RobotAgent::q_step(mdp::Rng& rng) {
  const auto& m = model_->grid->mdp;
  const std::uint32_t a = epsilon_greedy(q_, state_.index(), options_.q.exploration, rng);
  const mdp::Choice c(m.first_choice(state_).value() + a);
  const mdp::StepOutcome o = mdp::simulate_choice(world_, c, rng);
  (void)q_update(q_, state_.index(), a, o.reward, o.next.index(), options_.q);
  state_ = o.next;
  return o.reward;
}

EpisodeOutcome RobotAgent::run_episode(Role role, mdp::Rng& rng) {
  if (role.kind == RoleKind::Failed)
    throw std::invalid_argument("RobotAgent " + std::to_string(robot_.value()) +
                                ": a failed robot runs no episode");
  if (role.is_task() && role.task.index() >= num_tasks())
    throw std::invalid_argument("RobotAgent " + std::to_string(robot_.value()) + ": task index " +
                                std::to_string(role.task.value()) + " out of range");
  EpisodeOutcome out;
  out.robot = robot_;
  out.role = role;
  out.start_state = state_;
  const mdp::MdpState s0 = state_;
  const std::uint64_t horizon = model_->episode_length;

  if (!role.is_task()) {  // virtual task K+1: reward only (lines 20–25)
    for (std::uint64_t t = 0; t < horizon; ++t) out.reward += q_step(rng);
    out.end_state = state_;
    return out;
  }
  const std::size_t task = role.task.index();

  const TaskModel& tm = model_->tasks[task];
  const mdp::ProductMdp& prod = tm.product;
  std::vector<double>& v = values_[task];
  mdp::ProductState p = prod.initial_state(s0);  // lines 12–13
  bool satisfied = p.valid() && prod.accepting(p);
  bool decided = satisfied || !p.valid() || prod.rejected(p);
  for (std::uint64_t t = 0; t < horizon; ++t) {
    if (!decided) {  // lines 15–19
      const mdp::ProductChoice pc = tm.policy.at(p);
      const mdp::ProductStepOutcome o = mdp::simulate_product_choice(world_, prod, pc, rng);
      (void)td0_update(v, p.index(), o.reward, o.next.index(), options_.td);
      out.reward += o.reward;
      p = o.next;
      state_ = o.next_mdp;
      if (prod.accepting(p)) satisfied = decided = true;
      else if (prod.rejected(p)) decided = true;
    } else {  // lines 20–25
      out.reward += q_step(rng);
    }
  }
  update_counts(task, s0, satisfied);  // line 26
  out.satisfied = satisfied;
  out.end_state = state_;  // line 27: the next episode starts here
  return out;
}

EpisodeOutcome RobotAgent::execute(const Assignment& assignment, mdp::Rng& rng) {
  return run_episode(sample_task(assignment, rng), rng);
}

void RobotAgent::update_counts(std::size_t task, mdp::MdpState s0, bool satisfied) {
  // Lines 28–32: n += 1, n_S or n_F += 1, and refresh the confidence bound of (task, p0).
  std::uint64_t& n = n_[task][s0.index()];
  std::uint64_t& ns = n_s_[task][s0.index()];
  ++n;
  if (satisfied) ++ns;
  // Below the switch threshold the bound is not reported (line 37), so computing it can wait.
  if (n >= options_.confidence.switch_after)
    confidence_[task][s0.index()] = confidence_lower_bound(n, ns, options_.confidence);
}

LearnedState RobotAgent::learned() const {
  LearnedState out;
  out.state = state_;
  out.values = values_;
  out.n = n_;
  out.n_success = n_s_;
  out.q.assign(q_.entries().begin(), q_.entries().end());
  return out;
}

void RobotAgent::restore(const LearnedState& st) {
  const std::string who = "RobotAgent " + std::to_string(robot_.value()) + ": restore: ";
  const std::size_t k_count = num_tasks();
  const std::size_t states = model_->grid->mdp.num_states();
  if (!st.state.valid() || st.state.index() >= states)
    throw std::invalid_argument(who + "current state outside the MDP");
  if (st.values.size() != k_count || st.n.size() != k_count || st.n_success.size() != k_count)
    throw std::invalid_argument(who + "the state has " + std::to_string(st.values.size()) +
                                " tasks, the model " + std::to_string(k_count));
  for (std::size_t k = 0; k < k_count; ++k) {
    if (st.values[k].size() != values_[k].size() || st.n[k].size() != states ||
        st.n_success[k].size() != states)
      throw std::invalid_argument(who + "task " + std::to_string(k) +
                                  " has tables of the wrong size");
    for (std::size_t s = 0; s < states; ++s)
      if (st.n_success[k][s] > st.n[k][s])
        throw std::invalid_argument(who + "task " + std::to_string(k) + ", state " +
                                    std::to_string(s) + ": more successes than episodes");
  }
  q_.set_entries(st.q);
  state_ = st.state;
  values_ = st.values;
  n_ = st.n;
  n_s_ = st.n_success;
  for (std::size_t k = 0; k < k_count; ++k)
    for (std::size_t s = 0; s < states; ++s)
      confidence_[k][s] = n_[k][s] >= options_.confidence.switch_after
                              ? confidence_lower_bound(n_[k][s], n_s_[k][s], options_.confidence)
                              : 0.0;
}

std::uint64_t RobotAgent::count(TaskId task, mdp::MdpState s) const {
  return n_.at(task.index()).at(s.index());
}
std::uint64_t RobotAgent::successes(TaskId task, mdp::MdpState s) const {
  return n_s_.at(task.index()).at(s.index());
}

}  // namespace twtlkit::fleet
