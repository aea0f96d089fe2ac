#include "rl/run_record.hpp"

#include <stdexcept>

#include "rl/files.hpp"

namespace rl {

void RunRecord::save(const std::filesystem::path& dir) const {
  write_json_file(dir / "run.json", {{"seed", seed},
                                     {"episode_returns", episode_returns},
                                     {"episode_end_steps", episode_end_steps},
                                     {"checks", checks},
                                     {"progress", progress},
                                     {"train_seconds", train_seconds},
                                     {"extra", extra}});
}

RunRecord RunRecord::load(const std::filesystem::path& dir) {
  const auto file = dir / "run.json";
  const std::string text = read_text_file(file);
  try {
    const auto json = nlohmann::json::parse(text);
    RunRecord record;
    record.seed = whole_number(json, "seed");
    record.episode_returns = json.at("episode_returns").get<std::vector<double>>();
    record.episode_end_steps = json.at("episode_end_steps").get<std::vector<double>>();
    record.checks = json.at("checks");
    record.progress = json.at("progress").get<std::vector<std::vector<double>>>();
    record.train_seconds = json.at("train_seconds").get<double>();
    record.extra = json.at("extra");
    return record;
  } catch (const std::exception& error) {  // nlohmann's, or a seed that is no whole number
    throw std::runtime_error(file.string() + " is malformed: " + error.what());
  }
}

}  // namespace rl
