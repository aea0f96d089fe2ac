#pragma once
// What a training run (rl/training_run.hpp) drives: an agent bound to its
// training envs, behind one interface that hides the agent's family and its
// tensors. agents/trainees.hpp adapts the library's agents (DQN; A2C and PPO;
// REINFORCE); a new agent family needs one more adapter, not a new harness.

#include <cstdint>
#include <filesystem>
#include <functional>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "rl/diagnostic_rules.hpp"
#include "rl/diagnostics.hpp"
#include "rl/evaluation.hpp"
#include "rl/render/record_video.hpp"
#include "rl/wrappers.hpp"

namespace rl {

/// One logged number: a progress.csv column and, if `tag` is set, a
/// TensorBoard scalar under CleanRL's name for it ("losses/td_loss").
struct Metric {
  std::string column;
  std::string tag;
  double value = 0;
};

/// What the run knows when it asks a trainee to look for trouble.
struct RunFacts {
  bool trained = true;  ///< false: a policy file was only evaluated
  double eval_mean_return = 0;
  double train_recent_mean = 0;  ///< the last 20 training episodes
  std::int64_t env_steps = 0;
};

class Trainee {
 public:
  virtual ~Trainee() = default;

  /// Resets the training envs with `seed` and readies the agent (in place of
  /// load_checkpoint()).
  virtual void begin(std::uint64_t seed) = 0;
  /// One unit of training: a vector step and the updates due (DQN), a rollout
  /// and its update (A2C, PPO), a batch of whole episodes and its update
  /// (REINFORCE).
  virtual void advance() = 0;
  /// Episodes that ended during the last advance().
  virtual const std::vector<EpisodeRecord>& finished_episodes() const = 0;

  virtual std::int64_t env_steps() const = 0;
  virtual std::int64_t updates() const = 0;
  /// The run's length in its own unit (env steps, or episodes for REINFORCE),
  /// how much of it is used, and the unit's name.
  virtual std::int64_t budget() const = 0;
  virtual std::int64_t budget_used() const = 0;
  virtual std::string budget_unit() const = 0;
  /// The agent's own numbers for progress.csv and TensorBoard, in a fixed order.
  virtual std::vector<Metric> metrics() const = 0;
  /// Whether the numbers the last advance()'s updates left (losses, Q-values)
  /// are all finite. Asked after every advance(), so that a NaN stops the run
  /// at the step whose update made it, rather than at the next progress row
  /// (which checks metrics() too); it must cost next to nothing. The default
  /// leaves it to the rows.
  virtual bool updates_finite() const { return true; }
  /// Called after each progress row: metrics that summarise the episodes since
  /// the last row (a tabular agent's largest TD error) start again.
  virtual void start_interval() {}
  /// Whether each episode that ends may trigger a greedy check by itself (an
  /// agent whose policy changes every few steps, DQN's), rather than the
  /// training mean after each advance() (an agent whose policy changes only at
  /// its updates, the policy-gradient family's).
  virtual bool checks_each_episode() const { return false; }

  /// Plays one greedy (deterministic) episode on each of `episodes` envs side
  /// by side, env i reset with `seed + i`: a greedy check.
  virtual Evaluation greedy_check(int episodes, std::uint64_t seed) = 0;
  /// Keeps a copy of the current parameters as the best so far; puts the kept
  /// copy back (nothing if none was kept); saves and loads it with a checkpoint.
  virtual void keep_best() = 0;
  virtual void restore_best() = 0;
  virtual void save_best(const std::filesystem::path& dir) const = 0;
  virtual void load_best(const std::filesystem::path& dir) = 0;

  /// The saved policy's file name in the run folder.
  virtual std::string policy_file_name() const { return "policy.pt"; }
  /// Saves the policy to `path`, atomically: TorchScript for the deep agents.
  virtual void export_policy(const std::filesystem::path& path) = 0;
  /// Evaluates a saved policy file (this trainee's export, or one made
  /// elsewhere with the same signature) on a fresh env, episode i reset with
  /// `seed + i`: what is shipped is what is measured.
  virtual Evaluation evaluate_policy_file(const std::filesystem::path& path, int episodes,
                                          std::uint64_t seed) = 0;
  /// Films the first episodes of every evaluate_policy_file() that follows
  /// (an app's --video N); nullopt stops filming.
  void film_evaluations(std::optional<VideoRecording> recording) {
    filming_ = std::move(recording);
  }

  /// Whether save_checkpoint() works: a trainee of runs that last seconds may
  /// keep none (an interrupted run of it is run again, not resumed).
  virtual bool keeps_checkpoints() const { return true; }
  /// A whole checkpoint into `dir`, atomically: the agent, its envs, and the
  /// run's own files written by `extra` into the new folder.
  virtual void save_checkpoint(const std::filesystem::path& dir,
                               const std::function<void(const std::filesystem::path&)>& extra) = 0;
  /// Restores save_checkpoint's folder, in place of begin().
  virtual void load_checkpoint(const std::filesystem::path& dir) = 0;
  /// State of the trainee's own beyond the agent (e.g. observation statistics)
  /// that a checkpoint keeps; load_state gets back what state() gave.
  virtual nlohmann::json state() const { return nlohmann::json::object(); }
  virtual void load_state(const nlohmann::json& /*state*/) {}

  /// Adds warnings about what this family of agents can get wrong; after an
  /// evaluation alone too (facts.trained false). A warning given here takes
  /// the place of the run's own warning with the same code.
  virtual void diagnose(Diagnostics& /*diagnostics*/, const RunFacts& /*facts*/) const {}
  /// The rules that watch this family's progress rows as training goes
  /// (rl/diagnostic_rules.hpp): a fresh set for each run.
  virtual DiagnosticRules diagnostic_rules() const { return {}; }

 protected:
  /// The env an evaluate_policy_file() plays on: `env` itself, or `env` in a
  /// RecordVideo wrapper while film_evaluations() asks. Every override passes
  /// its env through here (the run reports one that does not).
  template <class Obs, class Act>
  std::unique_ptr<Env<Obs, Act>> filmed(std::unique_ptr<Env<Obs, Act>> env) const {
    if (!filming_) return env;
    return std::make_unique<RecordVideo<Obs, Act>>(std::move(env), *filming_);
  }

 private:
  std::optional<VideoRecording> filming_;
};

}  // namespace rl
