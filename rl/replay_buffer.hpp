#pragma once
// A uniform replay buffer, stored as contiguous tensors allocated once (capacity x
// obs_size floats, ...). Adding a transition writes through raw pointers and
// sampling gathers rows into fresh batch tensors, so the hot path runs no
// per-element torch operation. When full it overwrites its oldest record.
// `terminated` and `truncated` are stored apart: only termination stops
// bootstrapping.
//
// Observations have any shape (a vector {4}, an image {C, H, W}); each is one flat
// row-major row of floats, as envs and vector envs hold them. Actions are one
// integer (Discrete), several integers (MultiDiscrete) or several floats (a Box:
// SAC, TD3), as an ActionSpec says.
//
// Prioritized replay (Schaul et al., "Prioritized Experience Replay", ICLR 2016)
// is an option: transitions are drawn with probability p_i^alpha / sum p^alpha
// (proportional variant, a sum tree, stratified sampling), new ones at the
// highest priority so far, and each batch carries importance weights
// (N P(i))^-beta / max_j (N P(j))^-beta.

#include <torch/types.h>

#include <cstdint>
#include <filesystem>
#include <string>
#include <type_traits>
#include <vector>

#include "rl/random.hpp"
#include "rl/spaces.hpp"

namespace rl {

/// One sampled minibatch; row i of each tensor belongs to transition i.
struct ReplayBatch {
  torch::Tensor observations;  ///< [B, *observation_shape] float32
  /// [B] int64 (discrete), [B, dims] int64 (multi-discrete) or [B, dims] float32
  /// (continuous)
  torch::Tensor actions;
  torch::Tensor rewards;              ///< [B] float32 (an n-step return for n > 1)
  torch::Tensor next_observations;    ///< [B, *observation_shape] float32
  torch::Tensor terminated;           ///< [B] float32, 1 where the episode terminated
  torch::Tensor discounts;            ///< [B] float32, gamma^n for the bootstrap term
  torch::Tensor weights;              ///< [B] float32 importance weights (all 1 when uniform)
  std::vector<std::int64_t> indices;  ///< where each row came from, for update_priorities()
};

struct PrioritizedReplay {
  bool enabled = false;   ///< uniform sampling when false
  double alpha = 0.6;     ///< how much priorities count (0 = uniform)
  double epsilon = 1e-6;  ///< added to |TD error| so that no transition starves
};

/// What a replay buffer stores as a transition's action.
struct ActionSpec {
  enum class Kind {
    kDiscrete,       ///< one integer (Discrete): actions [B] int64
    kMultiDiscrete,  ///< `dims` integers (MultiDiscrete): actions [B, dims] int64
    kContinuous,     ///< `dims` floats (Box): actions [B, dims] float32
  };

  static ActionSpec discrete() { return {Kind::kDiscrete, 1}; }
  static ActionSpec multi_discrete(int dims) { return {Kind::kMultiDiscrete, dims}; }
  static ActionSpec continuous(int dims) { return {Kind::kContinuous, dims}; }
  /// The spec for actions of `space`: Discrete, MultiDiscrete of its size, or
  /// continuous with the Box's flat size.
  static ActionSpec for_space(const Space& space);

  bool operator==(const ActionSpec& other) const {
    return kind == other.kind && dims == other.dims;
  }
  bool operator!=(const ActionSpec& other) const { return !(*this == other); }

  Kind kind = Kind::kDiscrete;  ///< what one action is
  int dims = 1;                 ///< values per action: 1 for kDiscrete, positive otherwise
};

/// "discrete", "multi-discrete (3 dims)" or "continuous (2 dims)", for messages.
std::string describe(const ActionSpec& spec);

class ReplayBuffer {
 public:
  /// Flat observations of `observation_size` floats and discrete actions.
  ReplayBuffer(std::int64_t capacity, int observation_size, std::uint64_t seed,
               PrioritizedReplay prioritized = {});
  /// Observations of `observation_shape` (e.g. {4, 10, 10}) and actions as `actions`
  /// says. Throws std::invalid_argument naming a non-positive capacity, dimension
  /// or action size.
  ReplayBuffer(std::int64_t capacity, std::vector<int> observation_shape, ActionSpec actions,
               std::uint64_t seed, PrioritizedReplay prioritized = {});

  /// Stores one transition with a discrete action; observations are
  /// observation_size() floats each. `discount` multiplies the bootstrap value
  /// (gamma for a one-step transition, gamma^n for an n-step one); `truncated` is
  /// kept for inspection but, unlike `terminated`, does not stop bootstrapping.
  /// Throws std::invalid_argument if the buffer does not store discrete actions.
  void add(const float* observation, std::int64_t action, float reward,
           const float* next_observation, bool terminated, bool truncated, float discount);
  /// As above with an action of action_dims() values: floats for continuous
  /// actions, ints or int64s for multi-discrete ones (an Eigen::VectorXi's data()).
  /// Throws std::invalid_argument if the buffer stores another kind. (A template
  /// only so that a literal 0 as the action still means the discrete action 0 and
  /// not a null pointer.)
  template <class T, class = std::enable_if_t<std::is_same_v<T, float> || std::is_same_v<T, int> ||
                                              std::is_same_v<T, std::int64_t>>>
  void add(const float* observation, const T* action, float reward, const float* next_observation,
           bool terminated, bool truncated, float discount) {
    write_action(action);
    store(observation, reward, next_observation, terminated, truncated, discount);
  }

  /// `batch_size` transitions drawn with replacement (uniformly, or by priority with
  /// importance-weight exponent `beta`); throws if empty.
  ReplayBatch sample(int batch_size, double beta = 1.0);
  /// Sets the priorities of sampled transitions from their new |TD errors|.
  void update_priorities(const std::vector<std::int64_t>& indices, const torch::Tensor& td_errors);
  bool prioritized() const { return prioritized_.enabled; }
  /// The sampling probability of record `index` (1 / size when uniform).
  double probability(std::int64_t index) const;

  std::int64_t size() const { return size_; }
  std::int64_t capacity() const { return capacity_; }
  /// Floats per observation: the product of observation_shape().
  int observation_size() const { return observation_size_; }
  const std::vector<int>& observation_shape() const { return observation_shape_; }
  const ActionSpec& action_spec() const { return action_spec_; }
  /// Values per action (1 for discrete actions).
  int action_dims() const { return action_spec_.dims; }
  /// The bytes one stored transition takes: two observations of floats, the
  /// action (int64s or floats), and reward, terminated, truncated and discount
  /// (a float each).
  std::size_t transition_bytes() const;
  /// The bytes the buffer holds, all allocated when it is made and none after:
  /// capacity() * transition_bytes(), and the sum tree's doubles when prioritized.
  std::size_t bytes() const;
  /// Where the next transition goes (the oldest record once full).
  std::int64_t position() const { return position_; }
  bool truncated_at(std::int64_t index) const { return truncated_.data_ptr<float>()[index] != 0; }
  float reward_at(std::int64_t index) const { return rewards_.data_ptr<float>()[index]; }

  /// Saves and restores contents, position and the sampling generator. load()
  /// also reads files written before observation shapes and action kinds existed
  /// (flat observations, discrete actions); it throws std::runtime_error naming
  /// the file and what differs when the file was saved by a buffer of another
  /// capacity, observation shape, action kind or prioritized setting.
  void save(const std::filesystem::path& path) const;
  void load(const std::filesystem::path& path);

 private:
  std::int64_t capacity_;
  std::vector<int> observation_shape_;
  int observation_size_;
  ActionSpec action_spec_;
  std::int64_t size_ = 0;
  std::int64_t position_ = 0;
  torch::Tensor observations_, next_observations_, actions_, rewards_, terminated_, truncated_,
      discounts_;
  Rng rng_;
  PrioritizedReplay prioritized_;
  // Sum tree over priority^alpha: leaves at [leaves_, 2 * leaves_), node i holds the
  // sum of its children 2i and 2i + 1; the root is node 1.
  std::int64_t leaves_ = 1;
  std::vector<double> tree_;
  double max_priority_ = 1.0;
  void set_priority(std::int64_t index, double priority_alpha);
  /// Throws unless actions are of `kind`; `given` says what add() received.
  void require_actions(ActionSpec::Kind kind, const char* given) const;
  // Action `position_` of a multi-value action (the kind is checked).
  void write_action(const float* action);
  void write_action(const int* action);
  void write_action(const std::int64_t* action);
  // Everything but the action at `position_`, then moves on.
  void store(const float* observation, float reward, const float* next_observation, bool terminated,
             bool truncated, float discount);
  template <class Self>
  static auto columns(Self& self);
  std::int64_t find_prefix(double mass) const;
};

}  // namespace rl
