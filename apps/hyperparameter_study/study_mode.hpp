#pragma once
// Study mode (`hyperparameter_study --study FILE.yaml`): tunes any app on the
// training run with the study engine of rl/study/. The study file
// (rl/study/study_file.hpp) is checked against the app before any trial runs
// (its keys by a dry run, the objective among its summary's keys); then
// workers take trials from the study's storage until its budget is reached:
// the sampler proposes parameters, each trial trains seeds_per_trial runs
// in-process, the first seed's greedy checks report intermediate values (one
// step per check) that the pruner may stop the trial at, and the objective is
// the mean of the runs' summary values (their interquartile mean from four
// runs up). A worker that dies leaves a trial whose heartbeat goes stale: the
// next worker fails it and tries its parameters again.
//
// Writes into the study folder: study.db (unless --storage names another),
// trials/<number>/seed_<k>/ (each run's folder), trials.csv, best_config.yaml
// (the app's whole config with the best parameters, runnable as it is) and
// summary.json.

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

#include "rl/study/study_file.hpp"

namespace rl::app::study {

struct StudyOptions {
  std::filesystem::path study_file;
  std::string storage;  ///< a storage URL or file; empty: <out>/study.db
  int workers = 1;      ///< processes taking trials side by side
  std::filesystem::path out;
  bool quiet = false;
  /// A RUNNING trial whose worker has not been heard from for this long is failed.
  double stale_after_seconds = 60;
};

/// Refuses a study file that cannot run: an unknown app, a key the app's config
/// does not have or a value it refuses, an objective its summary lacks, a
/// pruner without periodic greedy checks. Throws std::invalid_argument naming
/// the file and what is wrong.
void check_study(const rl::study::StudyFile& file);

/// Runs (or joins, or continues) the study to its budget and writes its files;
/// returns the summary. Interrupted (Ctrl-C, SIGTERM: rl/interrupt.hpp), its
/// trials in progress finish their step, checkpoint and are paused in the
/// storage, no file of a finished study is written, and the summary is
/// {"interrupted": true}: the same options later go on to the numbers of a
/// study never interrupted (one worker; with several, the order trials finish
/// in is the machine's).
nlohmann::json run_study_mode(const StudyOptions& options);

}  // namespace rl::app::study
