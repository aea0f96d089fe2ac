#pragma once
// What every app shares: the command-line contract (--config, --set, --seed, --out,
// --env, --kw), loading configs by file or by shipped name, the run folder, and a
// main() wrapper that turns any error into a one-line reason and exit status 1.
//
// A training app's run is also a library function (RunRequest -> summary), so
// that the hyperparameter study runs trials in-process (apps/common/app_runs.hpp);
// the executable parses its command line into a RunRequest and calls it.

#include <CLI/CLI.hpp>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "apps/common/shipped_configs.hpp"
#include "rl/config.hpp"
#include "rl/parse.hpp"
#include "rl/run_lock.hpp"
#include "rl/training_run.hpp"

namespace rl::app {

struct CommonOptions {
  std::string config;             ///< a YAML file, or the name of a shipped config
  std::vector<std::string> sets;  ///< key=value overrides, applied after the file
  std::uint64_t seed = 0;         ///< the run's one seed
  std::string out;                ///< run folder; default runs/<app>/<time>
  std::string env;                ///< env ID; empty: the config's
  std::vector<std::string> kw;    ///< env keywords key=value
};

/// Adds the contract's options to `cli`; `with_env` adds --env and --kw.
void add_common_options(CLI::App& cli, CommonOptions& options, bool with_env,
                        const ShippedConfigs& shipped);

/// Applies `config_arg` (a path to a YAML file, or a shipped name; empty means
/// `default_name`) and then every --set to `binder`.
void load_config(Config& binder, const std::string& config_arg, const std::string& default_name,
                 const std::vector<std::string>& sets, const ShippedConfigs& shipped);

/// --kw assignments as keywords; throws naming a malformed one.
Kwargs parse_kwargs(const std::vector<std::string>& assignments);

/// The run folder: `out` if given, else runs/<app>/<YYYYmmdd-HHMMSS>; created.
std::filesystem::path prepare_run_dir(const std::string& out, const std::string& app);

/// Runs `body`; an exception becomes "<app>: <reason>" on stderr and exit status 1.
int guarded_main(const std::string& app, const std::function<int()>& body);
/// An app's exit status for the summary its run returned: rl::kInterruptedStatus
/// for a run interrupted (Ctrl-C) before its end, also for an app of several
/// runs that stopped between two of them; else 0.
int exit_status(const nlohmann::json& summary);
/// Whether the run folder `dir` holds an interrupted run that can go on from
/// a checkpoint (its interrupted.json says so; a run of seconds keeps none).
bool resumable_run(const std::filesystem::path& dir);

/// The number at a key of an app's summary.json, dotted for nested ones
/// ("checks.steps_to_solve"); throws naming the key if it is missing or not a number.
double summary_number(const nlohmann::json& summary, const std::string& key);

/// One run of a training app, as its command line or an in-process caller asks.
struct RunRequest {
  CommonOptions options;
  std::string resume_dir;       ///< continue the killed run in this folder
  std::int64_t stop_after = 0;  ///< stop as if killed after this many env steps
  bool quiet = false;           ///< no progress line and no printed report
  /// The run's PNG plots; a study's trials go without them (the study plots
  /// what it compares), which saves most of a short run's time.
  bool plots = true;
  /// Apps with several algorithms (lunar_lander): the one to run; without
  /// --config, its shipped config is the default.
  std::string algo;
  std::string eval_policy;  ///< evaluate this TorchScript policy instead of training
  /// Film the first this many evaluation episodes of the final policy
  /// (videos/evaluation-episode-<k>.mp4 and .gif); 0 = none.
  int video = 0;
  /// Only load and check the config (keys, values, ranges): no run folder, no
  /// training; the summary is dry_run_summary()'s. The study checks a study
  /// file's parameters with it before any trial runs.
  bool dry_run = false;
  RunCallbacks callbacks;  ///< greedy-check reports (a pruner) and extra summary fields
};

/// An app's run as a library function: trains, writes the run folder and
/// returns summary.json's content. Throws std::invalid_argument (or
/// ConfigError) on a bad request.
using AppRun = std::function<nlohmann::json(const RunRequest&)>;

/// Adds --resume, --stop-after and --video, and the common options, to `cli`.
void add_run_options(CLI::App& cli, RunRequest& request, const ShippedConfigs& shipped);
/// Adds --video alone, for an app that does not resume.
void add_video_option(CLI::App& cli, RunRequest& request);

/// The config of a request: a resumed run's own config.yaml (and nothing else
/// may be given with --resume), or --config (default `default_name`) and every
/// --set. `env` and `kwargs` take --env and --kw.
void load_run_config(Config& binder, const RunRequest& request, const std::string& default_name,
                     const ShippedConfigs& shipped, std::string& env, Kwargs& kwargs);

/// The algorithm a request of an app with several runs: --algo, or the
/// config's `algo` key, read ahead of the rest (whose keys depend on it) from
/// the config load_run_config would load; `algos` lists the choices, the
/// first the default.
std::string chosen_algo(const RunRequest& request, const std::string& app,
                        const std::vector<std::string>& algos, const std::string& default_config,
                        const ShippedConfigs& shipped);

/// A run folder, and this process's lock on it (rl/run_lock.hpp), held while
/// the object lives: keep it for the whole run.
struct RunFolder {
  std::filesystem::path path;
  RunLock lock;
};

/// The request's run folder, created and locked (a second process on it is
/// refused, naming the first), with config.yaml written unless resuming.
RunFolder open_run_dir(const RunRequest& request, const std::string& app, const Config& binder);

/// What a dry run returns: {"dry_run": true, "config": the YAML it would run,
/// "objectives": the numeric keys its summary will have, the training run's and
/// `app_keys`}.
nlohmann::json dry_run_summary(const Config& binder, const std::vector<std::string>& app_keys = {});

/// The seed of an app whose run holds many training runs (each of whose
/// checkpoints keeps its own): the request's, written to run_dir/`file`, and
/// read back from there by a resumed request. Throws std::invalid_argument
/// naming the folder when a resumed one has no such file (not this app's run).
std::uint64_t persisted_seed(const RunRequest& request, const std::filesystem::path& run_dir,
                             const std::string& file, const std::string& what);

/// The RunSetup of a request: where, which seed, resume and stop-after, quiet.
RunSetup run_setup(const RunRequest& request, const std::string& app, std::string title,
                   const std::filesystem::path& run_dir);

/// Parses `argv` into a request and runs `run`: exit status 0, or the CLI's
/// own for --help. `extend` adds an app's own options to the request's fields
/// (--algo, --eval-only / --policy).
int run_main(int argc, char** argv, const std::string& description, const ShippedConfigs& shipped,
             const AppRun& run, const std::function<void(CLI::App&, RunRequest&)>& extend = {});

}  // namespace rl::app
