#include "apps/common/app.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <chrono>
#include <cstdio>
#include <ctime>

#include "rl/files.hpp"
#include "rl/interrupt.hpp"

namespace rl::app {
namespace {

std::vector<std::string> names_of(const ShippedConfigs& shipped) {
  std::vector<std::string> names;
  for (const auto& c : shipped) names.push_back(c.name);
  return names;
}

}  // namespace

void add_common_options(CLI::App& cli, CommonOptions& options, bool with_env,
                        const ShippedConfigs& shipped) {
  cli.add_option(
      "--config", options.config,
      fmt::format("YAML config file, or a shipped config: {}", fmt::join(names_of(shipped), ", ")));
  cli.add_option("--set", options.sets, "override one config key: key=value (repeatable)");
  cli.add_option("--seed", options.seed, "the run's seed; every generator derives from it");
  cli.add_option("--out", options.out, "run folder (default runs/<app>/<time>)");
  if (with_env) {
    cli.add_option("--env", options.env, "environment ID (see rl_env list)");
    cli.add_option("--kw", options.kw, "env keyword key=value (repeatable)");
  }
}

void load_config(Config& binder, const std::string& config_arg, const std::string& default_name,
                 const std::vector<std::string>& sets, const ShippedConfigs& shipped) {
  const std::string chosen = config_arg.empty() ? default_name : config_arg;
  bool found = false;
  for (const auto& config : shipped) {
    if (config.name == chosen) {
      binder.load_string(config.yaml, "shipped config '" + chosen + "'");
      found = true;
    }
  }
  if (!found) {
    if (!std::filesystem::exists(chosen)) {
      throw ConfigError(
          fmt::format("--config {}: no such file, and no shipped config of that name "
                      "(shipped: {})",
                      chosen, fmt::join(names_of(shipped), ", ")));
    }
    binder.load_file(chosen);
  }
  for (const auto& assignment : sets) binder.set(assignment);
}

Kwargs parse_kwargs(const std::vector<std::string>& assignments) {
  Kwargs kwargs;
  for (const auto& text : assignments) {
    auto [key, value] = split_assignment(text, "--kw");
    kwargs[key] = value;
  }
  return kwargs;
}

std::filesystem::path prepare_run_dir(const std::string& out, const std::string& app) {
  std::filesystem::path dir = out;
  if (dir.empty()) {
    const std::time_t now = std::time(nullptr);
    char stamp[32];
    std::strftime(stamp, sizeof stamp, "%Y%m%d-%H%M%S", std::localtime(&now));
    dir = std::filesystem::path("runs") / app / stamp;
  }
  std::filesystem::create_directories(dir);
  return dir;
}

int exit_status(const nlohmann::json& summary) {
  // An app of several runs may stop between them with {"stopped": true} alone.
  const bool interrupted = summary.value("interrupted", false) ||
                           (summary.value("stopped", false) && interrupt_requested());
  return interrupted ? kInterruptedStatus : 0;
}

bool resumable_run(const std::filesystem::path& dir) {
  const auto marker = dir / "interrupted.json";
  if (!std::filesystem::exists(marker)) return false;
  // A marker that cannot be read is no promise: the run starts again.
  const auto read =
      nlohmann::json::parse(read_text_file(marker), nullptr, /*allow_exceptions=*/false);
  return read.is_object() && read.value("resumable", false) == true;
}

int guarded_main(const std::string& app, const std::function<int()>& body) {
  try {
    return body();
  } catch (const std::exception& error) {
    // One line: LibTorch's messages carry a backtrace after the first.
    const std::string what = error.what();
    std::fprintf(stderr, "%s: error: %s\n", app.c_str(), what.substr(0, what.find('\n')).c_str());
    return 1;
  }
}

void add_run_options(CLI::App& cli, RunRequest& request, const ShippedConfigs& shipped) {
  add_common_options(cli, request.options, /*with_env=*/true, shipped);
  cli.add_option("--resume", request.resume_dir,
                 "continue the killed run in this folder from its last checkpoint");
  cli.add_option("--stop-after", request.stop_after,
                 "stop after this many env steps as if killed (to try --resume)");
  add_video_option(cli, request);
}

void add_video_option(CLI::App& cli, RunRequest& request) {
  cli.add_option("--video", request.video,
                 "film the first N evaluation episodes of the final policy as MP4 and GIF "
                 "(videos/ in the run folder)")
      ->check(CLI::Range(0, 1000));
}

void load_run_config(Config& binder, const RunRequest& request, const std::string& default_name,
                     const ShippedConfigs& shipped, std::string& env, Kwargs& kwargs) {
  const auto& options = request.options;
  if (!request.resume_dir.empty()) {  // the run's own config, as it was written
    if (!options.config.empty() || !options.sets.empty() || !options.out.empty() ||
        !options.env.empty() || !options.kw.empty() || !request.algo.empty()) {
      throw std::invalid_argument(
          "--resume takes the run's own config; drop --config, --set, --algo, --env, --kw and "
          "--out");
    }
    binder.load_file(std::filesystem::path(request.resume_dir) / "config.yaml");
    return;
  }
  load_config(binder, options.config, default_name, options.sets, shipped);
  if (!options.env.empty()) env = options.env;
  for (const auto& [key, value] : parse_kwargs(options.kw)) kwargs[key] = value;
}

RunFolder open_run_dir(const RunRequest& request, const std::string& app, const Config& binder) {
  const bool resuming = !request.resume_dir.empty();
  const auto dir = prepare_run_dir(resuming ? request.resume_dir : request.options.out, app);
  RunFolder folder{dir, RunLock(dir)};  // before any file of the run is written
  if (!resuming) write_file_atomically(dir / "config.yaml", binder.to_yaml());
  return folder;
}

nlohmann::json dry_run_summary(const Config& binder, const std::vector<std::string>& app_keys) {
  std::vector<std::string> keys = TrainingRun::summary_keys();
  keys.insert(keys.end(), app_keys.begin(), app_keys.end());
  return {{"dry_run", true}, {"config", binder.to_yaml()}, {"objectives", keys}};
}

std::uint64_t persisted_seed(const RunRequest& request, const std::filesystem::path& run_dir,
                             const std::string& file, const std::string& what) {
  const auto path = run_dir / file;
  if (request.resume_dir.empty()) {
    write_json_file(path, {{"seed", request.options.seed}});
    return request.options.seed;
  }
  if (!std::filesystem::exists(path)) {
    throw std::invalid_argument(run_dir.string() + " has no " + file + ": not " + what);
  }
  try {
    return rl::whole_number(nlohmann::json::parse(read_text_file(path)), "seed");
  } catch (const std::invalid_argument& error) {
    throw std::invalid_argument(path.string() + " is malformed: " + error.what());
  }
}

RunSetup run_setup(const RunRequest& request, const std::string& app, std::string title,
                   const std::filesystem::path& run_dir) {
  RunSetup setup;
  setup.app = app;
  setup.title = std::move(title);
  setup.run_dir = run_dir;
  setup.seed = request.options.seed;
  setup.resuming = !request.resume_dir.empty();
  setup.stop_after = request.stop_after;
  setup.quiet = request.quiet;
  setup.plots = request.plots;
  setup.video_episodes = request.video;
  return setup;
}

int run_main(int argc, char** argv, const std::string& description, const ShippedConfigs& shipped,
             const AppRun& run, const std::function<void(CLI::App&, RunRequest&)>& extend) {
  CLI::App cli{description};
  RunRequest request;
  add_run_options(cli, request, shipped);
  if (extend) extend(cli, request);
  try {
    cli.parse(argc, argv);
  } catch (const CLI::ParseError& error) {
    return cli.exit(error);
  }
  install_interrupt_handlers();
  return exit_status(run(request));
}

std::string chosen_algo(const RunRequest& request, const std::string& app,
                        const std::vector<std::string>& algos, const std::string& default_config,
                        const ShippedConfigs& shipped) {
  if (!request.algo.empty()) return request.algo;
  std::string algo = algos.front(), env;
  Kwargs kwargs;
  Config peek(app);
  peek.ignore_unknown_keys();
  peek.bind_choice("algo", &algo, algos, "the algorithm");
  load_run_config(peek, request, default_config, shipped, env, kwargs);
  return algo;
}

double summary_number(const nlohmann::json& summary, const std::string& key) {
  const nlohmann::json* node = &summary;
  std::size_t start = 0;
  while (true) {
    const auto dot = key.find('.', start);
    const auto part = key.substr(start, dot - start);
    if (!node->is_object() || !node->contains(part)) {
      throw std::runtime_error("the summary has no key " + key);
    }
    node = &node->at(part);
    if (dot == std::string::npos) break;
    start = dot + 1;
  }
  if (!node->is_number()) throw std::runtime_error("summary key " + key + " is not a number");
  return node->get<double>();
}

}  // namespace rl::app
