#pragma once
// A rendered episode of a trained team (episode.png): every step's frame on
// one sheet, each captioned with the step, the team reward it paid and, on a
// message channel, the message each agent sent; and videos of its episodes
// (--video).

#include <cstdint>
#include <filesystem>
#include <string>

#include "agents/training/team_trainee.hpp"
#include "rl/render/episode_film.hpp"
#include "rl/render/record_video.hpp"

namespace rl::app::multi_agent {

/// Adds `env`'s frame as it is now, with its caption ("start" before the
/// first step).
void film_step(EpisodeFilm& film, const MultiAgentEnv& env);

/// Plays an episode of the team policy file `policy_file` on a new env from
/// `make_env`, reset with `seed`, acting as `evaluation` says (as the shipped
/// policy was evaluated), and writes its sheet to `path` under `title`, to
/// which the team return and the length are added. With `recording`, its
/// first `recording->episodes` episodes (episode e reset with seed + e) are
/// filmed too. Returns the first episode's team return.
double write_policy_episode(const std::filesystem::path& path, const std::string& title,
                            const MultiAgentEnvMaker& make_env,
                            const std::filesystem::path& policy_file,
                            const TeamEvaluation& evaluation, std::uint64_t seed,
                            const VideoRecording* recording = nullptr);

}  // namespace rl::app::multi_agent
