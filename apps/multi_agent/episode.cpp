#include "apps/multi_agent/episode.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <optional>

#include "envs/multi_agent/message_channel.hpp"
#include "rl/torchscript_policy.hpp"

namespace rl::app::multi_agent {

void film_step(EpisodeFilm& film, const MultiAgentEnv& env) {
  if (env.elapsed_steps() == 0) {
    film.add(env.render(), "start");
    return;
  }
  std::string caption = fmt::format("step {}", env.elapsed_steps());
  const double paid = env.rewards().sum();
  if (paid != 0) caption += fmt::format(": {:+.2f}", paid);
  if (const auto* channel = dynamic_cast<const MessageChannel*>(&env)) {
    caption += fmt::format(", said {}", fmt::join(channel->last_messages(), " "));
  }
  film.add(env.render(), caption);
}

double write_policy_episode(const std::filesystem::path& path, const std::string& title,
                            const MultiAgentEnvMaker& make_env,
                            const std::filesystem::path& policy_file,
                            const TeamEvaluation& evaluation, std::uint64_t seed,
                            const VideoRecording* recording) {
  auto envs = multi_agent_vector_of(make_env, 1, AutoReset::kNextStep);
  const MultiAgentEnv& env = envs.env(0);
  TorchScriptPolicy policy(policy_file, env.observation_space().size(), env.action_space().n,
                           env.num_agents());
  Rng rng(derive_seed(seed, "evaluation actions"));
  std::optional<EpisodeRecorder> recorder;
  if (recording) recorder.emplace(*recording);
  const int episodes = std::max(1, recording ? recording->episodes : 0);
  EpisodeFilm film;
  double first_return = 0;
  for (int e = 0; e < episodes; ++e) {
    torch::Tensor memory = policy.initial_memory(env.num_agents());
    const Evaluation played =
        evaluate_team_batched(envs, seed + static_cast<std::uint64_t>(e),
                              policy_file_actor(policy, evaluation, rng, memory),
                              [&](const MultiAgentVectorEnv& watched) {
                                const MultiAgentEnv& now = watched.env(0);
                                if (e == 0) film_step(film, now);
                                if (!recorder) return;
                                if (now.elapsed_steps() == 0) {
                                  recorder->start(now);
                                } else {
                                  recorder->step(now, now.needs_reset());
                                }
                              });
    if (e > 0) continue;
    first_return = played.returns.front();
    film.write_sheet(path, fmt::format("{}: team return {:.2f} in {} steps", title, first_return,
                                       played.lengths.front()));
  }
  if (recorder) recorder->close();
  return first_return;
}

}  // namespace rl::app::multi_agent
