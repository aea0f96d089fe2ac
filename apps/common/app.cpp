#include "apps/common/app.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <chrono>
#include <cstdio>
#include <ctime>

#include "apps/common/shipped_configs.hpp"

namespace rl::app {

void add_common_options(CLI::App& cli, CommonOptions& options, bool with_env) {
  cli.add_option("--config", options.config,
                 fmt::format("YAML config file, or a shipped config: {}",
                             fmt::join(shipped_config_names(), ", ")));
  cli.add_option("--set", options.sets, "override one config key: key=value (repeatable)");
  cli.add_option("--seed", options.seed, "the run's seed; every generator derives from it");
  cli.add_option("--out", options.out, "run folder (default runs/<app>/<time>)");
  if (with_env) {
    cli.add_option("--env", options.env, "environment ID (see rl_env list)");
    cli.add_option("--kw", options.kw, "env keyword key=value (repeatable)");
  }
}

std::vector<std::string> shipped_config_names() {
  std::vector<std::string> names;
  for (const auto& c : shipped_configs()) names.push_back(c.name);
  return names;
}

void load_config(Config& binder, const std::string& config_arg, const std::string& default_name,
                 const std::vector<std::string>& sets) {
  const std::string chosen = config_arg.empty() ? default_name : config_arg;
  bool found = false;
  for (const auto& shipped : shipped_configs()) {
    if (shipped.name == chosen) {
      binder.load_string(shipped.yaml, "shipped config '" + chosen + "'");
      found = true;
    }
  }
  if (!found) {
    if (!std::filesystem::exists(chosen)) {
      throw ConfigError(
          fmt::format("--config {}: no such file, and no shipped config of that name "
                      "(shipped: {})",
                      chosen, fmt::join(shipped_config_names(), ", ")));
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

}  // namespace rl::app
