// Registry entries for the multi-agent family: the workshop's CoopGoal-v0, and
// Level-Based Foraging under lbforaging 2.0's IDs,
// Foraging[-{N}s]-{S}x{S}-{P}p-{F}f[-coop]-v3 (sight N, an S x S field, P
// players, F foods, cooperative food levels), each with the keywords its
// registration passes (levels 1-2, food levels 1 to the cap, 50 steps).

#include <fmt/format.h>

#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <string_view>

#include "envs/multi_agent/coop_goal.hpp"
#include "envs/multi_agent/level_based_foraging.hpp"
#include "envs/registry_entries.hpp"
#include "rl/parse.hpp"

namespace rl {
namespace {

std::unique_ptr<MultiAgentEnv> build_coop_goal(const KwargReader& kw) {
  CoopGoalParams params;
  params.size = kw.integer("size", params.size);
  params.map = kw.text("map", params.map);
  params.agents = kw.integer("agents", params.agents);
  params.stay = kw.boolean("stay", params.stay);
  const std::string reward = kw.text("reward", "team");
  if (reward != "team" && reward != "individual")
    kw.fail("reward", "is not one of team, individual");
  params.team_reward = reward == "team";
  params.goal_reward = kw.number("goal_reward", params.goal_reward);
  params.step_penalty = kw.number("step_penalty", params.step_penalty);
  params.partial = kw.boolean("partial", params.partial);
  return std::make_unique<CoopGoal>(params);  // validates, naming the env
}

/// Reads an lbforaging ID from left to right, in one pass. (Not std::regex:
/// libstdc++'s matcher recurses once per character of a digit run, and an ID
/// of some thousands of digits overflowed the stack.)
class IdReader {
 public:
  explicit IdReader(std::string_view id) : id_(id) {}
  /// Whether `literal` comes next; if so, it is read.
  bool literal(std::string_view literal) {
    if (id_.substr(at_, literal.size()) != literal) return false;
    at_ += literal.size();
    return true;
  }
  /// The digits that come next, read; nullopt if none do.
  std::optional<std::string> digits() {
    const std::size_t start = at_;
    while (at_ < id_.size() && id_[at_] >= '0' && id_[at_] <= '9') ++at_;
    if (at_ == start) return std::nullopt;
    return std::string(id_.substr(start, at_ - start));
  }
  bool at_end() const { return at_ == id_.size(); }

 private:
  std::string_view id_;
  std::size_t at_ = 0;
};

/// The keywords an lbforaging ID fixes, or nullopt if `id` is not one.
std::optional<Kwargs> foraging_preset(const std::string& id) {
  IdReader read(id);
  if (!read.literal("Foraging-")) return std::nullopt;
  auto first = read.digits();
  if (!first) return std::nullopt;
  std::optional<std::string> sight;
  if (read.literal("s-")) {
    sight = first;
    first = read.digits();
    if (!first) return std::nullopt;
  }
  const std::string rows = *first;
  if (!read.literal("x")) return std::nullopt;
  const auto cols = read.digits();
  if (!cols || !read.literal("-")) return std::nullopt;
  const auto players = read.digits();
  if (!players || !read.literal("p-")) return std::nullopt;
  const auto foods = read.digits();
  if (!foods || !read.literal("f")) return std::nullopt;
  const bool coop = read.literal("-coop");
  if (!read.literal("-v3") || !read.at_end()) return std::nullopt;
  Kwargs preset{{"players", *players},
                {"field_size", fmt::format("{}x{}", rows, *cols)},
                {"max_num_food", *foods},
                {"sight", sight.value_or(rows)},
                {"force_coop", coop ? "true" : "false"},
                {"max_episode_steps", "50"}};
  return preset;
}

std::unique_ptr<MultiAgentEnv> build_foraging(const KwargReader& kw) {
  ForagingParams params;
  params.players = kw.integer("players", params.players);
  params.min_player_level = kw.integer("min_player_level", params.min_player_level);
  params.max_player_level = kw.integer("max_player_level", params.max_player_level);
  // "ROWSxCOLS" or one side; each a whole number that fits an int (the field's
  // own limits are ForagingParams::validate's).
  const std::vector<std::string> sides = split_list(kw.text("field_size", "8x8"), 'x');
  std::vector<int> lengths;
  for (const auto& side : sides) {
    const auto length = parse_int(side);
    if (!length || *length < 0 || *length > std::numeric_limits<int>::max()) break;
    lengths.push_back(static_cast<int>(*length));
  }
  if (lengths.size() != sides.size() || lengths.empty() || lengths.size() > 2) {
    kw.fail("field_size", "is not ROWSxCOLS or one side");
  }
  params.rows = lengths.front();
  params.cols = lengths.back();
  params.min_food_level = kw.integer("min_food_level", params.min_food_level);
  if (kw.has("max_food_level") && !kw.text("max_food_level", "").empty()) {
    params.max_food_level = kw.integer("max_food_level", 0);
  }
  params.max_num_food = kw.integer("max_num_food", params.max_num_food);
  params.sight = kw.integer("sight", std::max(params.rows, params.cols));
  params.max_episode_steps = kw.integer("max_episode_steps", params.max_episode_steps);
  params.force_coop = kw.boolean("force_coop", params.force_coop);
  params.normalize_reward = kw.boolean("normalize_reward", params.normalize_reward);
  params.observe_agent_levels = kw.boolean("observe_agent_levels", params.observe_agent_levels);
  params.penalty = kw.number("penalty", params.penalty);
  params.truncate_at_limit = kw.boolean("truncate_at_limit", params.truncate_at_limit);
  return std::make_unique<LevelBasedForaging>(params);  // validates
}

}  // namespace

void register_multi_agent(std::vector<MultiAgentEnvSpec>& specs) {
  specs.push_back(
      {"CoopGoal-v0",
       "The workshop's cooperative task: agents on a grid must stand on the goal together",
       {},
       {{"size", "5", "grid side (without a map)"},
        {"map", "", "rows joined by '/', '.' free and '#' wall; empty: size x size free"},
        {"agents", "2", "agents on the grid"},
        {"stay", "false", "true: a fifth action, stay"},
        {"reward", "team",
         "team: all paid when all stand on the goal; individual: each paid "
         "once, for its own arrival"},
        {"goal_reward", "1", "the reward for the goal"},
        {"step_penalty", "0", "subtracted from every agent's reward each step"},
        {"partial", "false", "true: only agent_0 sees the goal and the others"}},
       {},
       50,
       build_coop_goal});
  specs.push_back(
      {"Foraging[-{N}s]-{S}x{S}-{P}p-{F}f[-coop]-v3",
       "Level-Based Foraging (lbforaging 2.0): players with levels load food together",
       foraging_preset,
       {{"players", "", "players (set by the ID)"},
        {"min_player_level", "1", "lowest player level"},
        {"max_player_level", "2", "highest player level"},
        {"field_size", "", "ROWSxCOLS (set by the ID)"},
        {"min_food_level", "1", "lowest food level"},
        {"max_food_level", "", "highest food level; empty: the three lowest player levels' sum"},
        {"max_num_food", "", "food items (set by the ID)"},
        {"sight", "", "how far a player sees (the field's side, or N with -Ns)"},
        {"force_coop", "", "true (-coop): every food needs the cap, so players must team up"},
        {"normalize_reward", "true", "a cleared field pays 1 in all"},
        {"observe_agent_levels", "true", "players' levels in the observation"},
        {"penalty", "0", "subtracted from each player of a failed load"},
        {"truncate_at_limit", "false",
         "true: the step limit truncates (lbforaging reports it as terminated)"}},
       {},
       std::nullopt,
       build_foraging});
}

}  // namespace rl
