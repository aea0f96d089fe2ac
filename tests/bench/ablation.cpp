// An ablation: one app config and variants of it (each a list of --set
// assignments), every variant trained on the same seeds in-process, one at a
// time or on --workers processes, and compared on one summary number with
// interquartile means and 95 % stratified-bootstrap intervals
// (rl/robust_stats.hpp), plus the probability that the first variant (the full
// agent) beats each other one on a fresh seed.
//
//   build/tests/bench/rl_ablation --app cartpole_dqn --config rainbow --seeds 5
//     --objective checks.steps_to_solve --direction minimize --out runs/ablation
//     --variant "Rainbow:" --variant "no C51:distributional=none" ...
// (one command line; tests/bench/rainbow_ablation.sh runs Rainbow's).
//
// A variant is NAME:SET SET ... (the sets separated by spaces). Trials whose
// run folder holds a summary are read back, not trained again. Writes
// ablation.md (the table) and summary.json into --out.
#include <fmt/format.h>

#include <CLI/CLI.hpp>
#include <cstdio>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "apps/common/app.hpp"
#include "apps/common/app_runs.hpp"
#include "apps/hyperparameter_study/workers.hpp"
#include "rl/files.hpp"
#include "rl/random.hpp"
#include "rl/robust_stats.hpp"

namespace {

namespace fs = std::filesystem;
using namespace rl;

struct Variant {
  std::string name;
  std::vector<std::string> sets;
};

Variant parse_variant(const std::string& text) {
  const auto colon = text.find(':');
  if (colon == std::string::npos || colon == 0) {
    throw std::invalid_argument("--variant needs NAME:SET SET ..., got \"" + text + "\"");
  }
  Variant variant{text.substr(0, colon), {}};
  std::istringstream sets(text.substr(colon + 1));
  for (std::string set; sets >> set;) variant.sets.push_back(set);
  return variant;
}

std::string slug(const std::string& name) {
  std::string text;
  for (char c : name) text += std::isalnum(static_cast<unsigned char>(c)) ? c : '_';
  return text;
}

struct Options {
  std::string app, config, objective = "eval_mean_return", direction = "maximize";
  int seeds = 5, workers = 1;
  std::uint64_t first_seed = 0;
  fs::path out;
  std::vector<Variant> variants;
  bool minimize() const { return direction == "minimize"; }
};

fs::path trial_dir(const Options& options, const Variant& variant, std::uint64_t seed) {
  return options.out / "trials" / slug(variant.name) / fmt::format("seed_{}", seed);
}

void run_trial(const Options& options, const Variant& variant, std::uint64_t seed) {
  const auto dir = trial_dir(options, variant, seed);
  if (fs::exists(dir / "summary.json")) return;
  app::RunRequest request;
  request.options.config = options.config;
  request.options.sets = variant.sets;
  request.options.seed = seed;
  request.options.out = dir.string();
  request.quiet = true;
  request.plots = false;
  app::find_app_run(options.app)(request);
}

struct Row {
  const Variant* variant;
  std::vector<double> objective, eval, seconds;
  Interval iqm_objective, iqm_eval, full_beats;
};

int run(const Options& options) {
  const int variants = static_cast<int>(options.variants.size());
  app::study::run_in_workers(options.workers, variants * options.seeds, [&](int job) {
    run_trial(options, options.variants[static_cast<std::size_t>(job % variants)],
              options.first_seed + static_cast<std::uint64_t>(job / variants));
  });
  Rng rng(derive_seed(0, "ablation bootstrap"));
  std::vector<Row> rows;
  for (const auto& variant : options.variants) {
    Row row{&variant, {}, {}, {}, {}, {}, {}};
    for (int i = 0; i < options.seeds; ++i) {
      const auto summary = nlohmann::json::parse(
          read_text_file(trial_dir(options, variant, options.first_seed + i) / "summary.json"));
      row.objective.push_back(app::summary_number(summary, options.objective));
      row.eval.push_back(app::summary_number(summary, "eval_mean_return"));
      row.seconds.push_back(app::summary_number(summary, "train_seconds"));
    }
    row.iqm_objective = iqm_interval({row.objective}, rng);
    row.iqm_eval = iqm_interval({row.eval}, rng);
    rows.push_back(std::move(row));
  }
  // P(the full agent does better than the variant on a fresh seed): lower is
  // better for a minimised objective, so both sides are negated.
  const auto oriented = [&](std::vector<double> values) {
    if (options.minimize()) {
      for (double& v : values) v = -v;
    }
    return values;
  };
  for (std::size_t k = 1; k < rows.size(); ++k) {
    rows[k].full_beats = probability_of_improvement_interval({oriented(rows.front().objective)},
                                                             {oriented(rows[k].objective)}, rng);
  }

  std::string table = fmt::format(
      "| variant | IQM {0} | 95 % CI | IQM evaluation | 95 % CI | P({1} better) | 95 % CI | "
      "median train s |\n| --- | --- | --- | --- | --- | --- | --- | --- |\n",
      options.objective, options.variants.front().name);
  nlohmann::json json_rows = nlohmann::json::array();
  for (std::size_t k = 0; k < rows.size(); ++k) {
    const Row& r = rows[k];
    auto seconds = r.seconds;
    std::sort(seconds.begin(), seconds.end());
    const double median_seconds = seconds[seconds.size() / 2];
    const std::string beats =
        k == 0 ? "| | "
               : fmt::format("| {:.2f} | [{:.2f}, {:.2f}] ", r.full_beats.estimate,
                             r.full_beats.low, r.full_beats.high);
    table += fmt::format(
        "| {} | {:.1f} | [{:.1f}, {:.1f}] | {:.1f} | [{:.1f}, {:.1f}] {}| {:.1f} |\n",
        r.variant->name, r.iqm_objective.estimate, r.iqm_objective.low, r.iqm_objective.high,
        r.iqm_eval.estimate, r.iqm_eval.low, r.iqm_eval.high, beats, median_seconds);
    json_rows.push_back({{"name", r.variant->name},
                         {"sets", r.variant->sets},
                         {"objective", r.objective},
                         {"eval", r.eval},
                         {"train_seconds", r.seconds},
                         {"iqm_objective", r.iqm_objective.estimate},
                         {"iqm_objective_ci", {r.iqm_objective.low, r.iqm_objective.high}},
                         {"iqm_eval", r.iqm_eval.estimate},
                         {"iqm_eval_ci", {r.iqm_eval.low, r.iqm_eval.high}}});
    if (k > 0) {
      json_rows.back()["full_beats"] = {{"estimate", r.full_beats.estimate},
                                        {"ci", {r.full_beats.low, r.full_beats.high}}};
    }
  }
  const std::string heading = fmt::format(
      "{} --config {}, seeds {}..{}; {} ({}); IQM over seeds with 95 % stratified-bootstrap "
      "intervals; P is the probability that {} does better than the row on a fresh seed.\n\n",
      options.app, options.config, options.first_seed, options.first_seed + options.seeds - 1,
      options.objective, options.direction, options.variants.front().name);
  write_file_atomically(options.out / "ablation.md", heading + table);
  write_json_file(options.out / "summary.json", {{"app", options.app},
                                                 {"config", options.config},
                                                 {"objective", options.objective},
                                                 {"direction", options.direction},
                                                 {"first_seed", options.first_seed},
                                                 {"seeds", options.seeds},
                                                 {"variants", json_rows}});
  fmt::print("{}{}", heading, table);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  return rl::app::guarded_main("rl_ablation", [&] {
    Options options;
    std::vector<std::string> variants;
    std::string out;
    CLI::App cli{"Train variants of an app config on the same seeds and compare them"};
    cli.add_option("--app", options.app, "the training app")->required();
    cli.add_option("--config", options.config, "its config")->required();
    cli.add_option("--variant", variants, "NAME:SET SET ... (the first is the full agent)")
        ->required();
    cli.add_option("--seeds", options.seeds, "seeds per variant")->check(CLI::PositiveNumber);
    cli.add_option("--seed", options.first_seed, "the first seed");
    cli.add_option("--objective", options.objective, "the summary number compared");
    cli.add_option("--direction", options.direction, "maximize | minimize")
        ->check(CLI::IsMember({"maximize", "minimize"}));
    cli.add_option("--workers", options.workers, "processes")->check(CLI::PositiveNumber);
    cli.add_option("--out", out, "the ablation's folder")->required();
    try {
      cli.parse(argc, argv);
    } catch (const CLI::ParseError& error) {
      return cli.exit(error);
    }
    for (const auto& v : variants) options.variants.push_back(parse_variant(v));
    if (options.variants.size() < 2) throw std::invalid_argument("give at least two --variant");
    options.out = out;
    fs::create_directories(options.out);
    return run(options);
  });
}
