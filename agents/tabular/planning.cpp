#include "agents/tabular/planning.hpp"

#include <cmath>
#include <limits>
#include <stdexcept>

namespace rl {
namespace {

// Q(s, a) = sum over outcomes of p * (r + gamma * V(s') unless terminal).
double backup(const TabularModel& model, const Eigen::VectorXd& values, int s, int a,
              double gamma) {
  double q = 0.0;
  for (const Outcome& o : model.outcomes(s, a)) {
    q += o.probability * (o.reward + (o.terminated ? 0.0 : gamma * values[o.next_state]));
  }
  return q;
}

struct Sweep {
  Eigen::VectorXd values;
  Eigen::MatrixXd q;
  int iterations = 0;
  bool converged = false;
};

Sweep iterate(const TabularModel& model, double gamma, double tolerance, int max_iterations) {
  Sweep sweep{Eigen::VectorXd::Zero(model.num_states),
              Eigen::MatrixXd::Zero(model.num_states, model.num_actions)};
  while (sweep.iterations < max_iterations) {
    ++sweep.iterations;
    double largest_change = 0.0;
    for (int s = 0; s < model.num_states; ++s) {
      for (int a = 0; a < model.num_actions; ++a)
        sweep.q(s, a) = backup(model, sweep.values, s, a, gamma);
      const double updated = sweep.q.row(s).maxCoeff();
      largest_change = std::max(largest_change, std::abs(updated - sweep.values[s]));
      sweep.values[s] = updated;  // Gauss-Seidel: later states see this sweep's values
    }
    if (largest_change <= tolerance) {
      sweep.converged = true;
      break;
    }
  }
  return sweep;
}

double start_value(const TabularModel& model, const Eigen::VectorXd& values) {
  double total = 0.0;
  for (int s = 0; s < model.num_states; ++s) total += model.initial_distribution[s] * values[s];
  return total;
}

}  // namespace

ValueIterationResult value_iteration(const TabularModel& model,
                                     const ValueIterationOptions& options) {
  if (!(options.gamma >= 0.0 && options.gamma <= 1.0)) {
    throw std::invalid_argument("value_iteration: gamma must be in [0, 1]");
  }
  const Sweep main = iterate(model, options.gamma, options.tolerance, options.max_iterations);
  const Sweep tie_break =
      iterate(model, options.tie_break_gamma, options.tolerance, options.max_iterations);

  ValueIterationResult result{main.values, main.q, std::vector<int>(model.num_states, 0),
                              main.iterations, main.converged};
  for (int s = 0; s < model.num_states; ++s) {
    const double best = main.q.row(s).maxCoeff();
    int chosen = -1;
    for (int a = 0; a < model.num_actions; ++a) {
      if (main.q(s, a) < best - options.tie_tolerance) continue;
      if (chosen < 0 || tie_break.q(s, a) > tie_break.q(s, chosen)) chosen = a;
    }
    result.policy[s] = chosen;
  }
  return result;
}

StationaryReference best_stationary_policy(const TabularModel& model, int horizon,
                                           const std::vector<double>& gammas) {
  if (gammas.empty()) throw std::invalid_argument("best_stationary_policy: no discounts given");
  StationaryReference best{0.0, {}, -std::numeric_limits<double>::infinity()};
  for (double gamma : gammas) {
    ValueIterationOptions options;
    options.gamma = gamma;
    auto result = value_iteration(model, options);
    const double score =
        horizon_return(model, one_hot_policy(result.policy, model.num_actions), horizon);
    if (score > best.horizon_return + 1e-12) best = {gamma, std::move(result.policy), score};
  }
  return best;
}

double finite_horizon_optimum(const TabularModel& model, int horizon) {
  Eigen::VectorXd values = Eigen::VectorXd::Zero(model.num_states);  // zero steps left
  Eigen::VectorXd next(model.num_states);
  for (int left = 1; left <= horizon; ++left) {
    for (int s = 0; s < model.num_states; ++s) {
      double best = -std::numeric_limits<double>::infinity();
      for (int a = 0; a < model.num_actions; ++a)
        best = std::max(best, backup(model, values, s, a, 1.0));
      next[s] = best;
    }
    values.swap(next);
  }
  return start_value(model, values);
}

double horizon_return(const TabularModel& model, const Eigen::MatrixXd& policy, int horizon) {
  if (policy.rows() != model.num_states || policy.cols() != model.num_actions) {
    throw std::invalid_argument("horizon_return: policy must be states x actions");
  }
  Eigen::VectorXd values = Eigen::VectorXd::Zero(model.num_states);
  Eigen::VectorXd next(model.num_states);
  for (int left = 1; left <= horizon; ++left) {
    for (int s = 0; s < model.num_states; ++s) {
      double expected = 0.0;
      for (int a = 0; a < model.num_actions; ++a) {
        if (policy(s, a) > 0.0) expected += policy(s, a) * backup(model, values, s, a, 1.0);
      }
      next[s] = expected;
    }
    values.swap(next);
  }
  return start_value(model, values);
}

Eigen::MatrixXd one_hot_policy(const std::vector<int>& actions, int num_actions) {
  Eigen::MatrixXd policy =
      Eigen::MatrixXd::Zero(static_cast<Eigen::Index>(actions.size()), num_actions);
  for (std::size_t s = 0; s < actions.size(); ++s)
    policy(static_cast<Eigen::Index>(s), actions[s]) = 1.0;
  return policy;
}

Eigen::MatrixXd greedy_policy(const Eigen::MatrixXd& q, bool random_ties) {
  Eigen::MatrixXd policy = Eigen::MatrixXd::Zero(q.rows(), q.cols());
  for (Eigen::Index s = 0; s < q.rows(); ++s) {
    Eigen::Index first = 0;
    const double best = q.row(s).maxCoeff(&first);
    if (!random_ties) {
      policy(s, first) = 1.0;
      continue;
    }
    const auto tied = (q.row(s).array() == best).cast<double>();
    policy.row(s) = tied / tied.sum();
  }
  return policy;
}

}  // namespace rl
