#pragma once
// What every app shares: the command-line contract (--config, --set, --seed, --out,
// --env, --kw), loading configs by file or by shipped name, the run folder, and a
// main() wrapper that turns any error into a one-line reason and exit status 1.

#include <CLI/CLI.hpp>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "rl/config.hpp"
#include "rl/parse.hpp"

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
void add_common_options(CLI::App& cli, CommonOptions& options, bool with_env);

/// Names of the configs this app ships.
std::vector<std::string> shipped_config_names();

/// Applies `config_arg` (a path to a YAML file, or a shipped name; empty means
/// `default_name`) and then every --set to `binder`.
void load_config(Config& binder, const std::string& config_arg, const std::string& default_name,
                 const std::vector<std::string>& sets);

/// --kw assignments as keywords; throws naming a malformed one.
Kwargs parse_kwargs(const std::vector<std::string>& assignments);

/// The run folder: `out` if given, else runs/<app>/<YYYYmmdd-HHMMSS>; created.
std::filesystem::path prepare_run_dir(const std::string& out, const std::string& app);

/// Runs `body`; an exception becomes "<app>: <reason>" on stderr and exit status 1.
int guarded_main(const std::string& app, const std::function<int()>& body);

}  // namespace rl::app
