#pragma once
// A study file: what to tune (an app and its config), what to maximise or
// minimise (a key of the app's summary.json), how (sampler, pruner, budget,
// seeds per trial) and over what (the search space, as --set keys):
//
//   name: frozen-lake-alpha
//   app: frozen_lake                # any app on the training run
//   config: slippery_4x4            # its shipped config or a file
//   env_kwargs: {}                  # optional
//   sets: [episodes=20000]          # optional: fixed --set overrides of every trial
//   objective: success_rate         # a key of the app's summary.json
//   direction: maximize             # or minimize
//   seeds_per_trial: 2              # aggregated by the mean; IQM from 4 seeds up
//   trials: 40
//   sampler: tpe                    # grid | random | tpe
//   pruner: median                  # none | median | successive_halving
//   seed: 0                         # the sampler's seed
//   fresh_seeds: 10                 # the best config re-run on seeds never tried
//   report: [train_seconds]         # optional: more summary keys the final word compares
//   params:
//     alpha.start: {type: float, low: 0.01, high: 0.5, log: true}
//
// Parsing checks the file on its own (every field, the search space); whether
// the app, its keys and the objective exist is the study app's check.

#include <cstdint>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "rl/parse.hpp"
#include "rl/study/search_space.hpp"
#include "rl/study/trial.hpp"

namespace rl::study {

struct StudyFile {
  std::string name;
  std::string app;
  std::string config;  ///< empty: the app's default
  Kwargs env_kwargs;
  std::vector<std::string> sets;  ///< key=value, before each trial's parameters
  std::string objective;
  Direction direction = Direction::kMaximize;
  int seeds_per_trial = 1;
  int trials = 0;
  std::string sampler = "tpe";
  std::string pruner = "none";
  std::uint64_t seed = 0;
  int fresh_seeds = 10;
  /// Summary keys the fresh-seed comparison reports beside the objective.
  std::vector<std::string> report;
  SearchSpace params;
  std::string source;  ///< the file it came from, for messages

  /// Everything above but `report` (what the study prints does not change its
  /// trials) and the source, as stored with the study: workers join a study
  /// only with the same file.
  nlohmann::json spec() const;
};

/// Parses a study file's text; `source` names it in errors. Throws ConfigError
/// ("<source>:<line>: <key>: <reason>") for malformed YAML, an unknown or
/// missing field, a bad value, or a bad search space.
StudyFile parse_study_file(const std::string& yaml, const std::string& source);
/// Reads and parses the file at `path`.
StudyFile load_study_file(const std::filesystem::path& path);

}  // namespace rl::study
