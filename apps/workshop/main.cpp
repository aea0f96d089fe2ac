// workshop: runs every exercise with its default settings and writes
// runs/<time>/REPORT.md and report.html (apps/workshop/report.hpp): a results
// table (metric, target, reached?) with the plots and a video of each
// exercise's final policy.
//
// Each exercise is run by its own app, as a user would run it, into a folder of
// the report; the table is read back from the apps' summary.json files.
// Ctrl-C stops the app in progress at a checkpoint (apps/workshop/app_process.hpp)
// and writes the report so far; the same command then goes on in the folder:
// finished runs are read back, the interrupted one resumes, the rest run.

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <cstdlib>
#include <nlohmann/json.hpp>

#include "apps/common/app.hpp"
#include "apps/workshop/app_process.hpp"
#include "apps/workshop/exercises.hpp"
#include "apps/workshop/report.hpp"
#include "rl/files.hpp"
#include "rl/interrupt.hpp"

namespace rl::app {
namespace {
namespace fs = std::filesystem;
using nlohmann::json;
using workshop::Exercise;
using workshop::Report;
using workshop::ResultRow;
using workshop::RunSection;

// The apps sit beside this one when installed, and in sibling folders of the
// build tree.
fs::path find_app(const std::string& app) {
  const fs::path self = fs::read_symlink("/proc/self/exe").parent_path();
  for (const fs::path& candidate : {self / app, self.parent_path() / app / app}) {
    if (fs::exists(candidate)) return candidate;
  }
  throw std::runtime_error("cannot find the app '" + app + "' next to " + self.string());
}

std::string quoted(const std::string& text) {
  std::string out = "'";
  for (char c : text) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return out + "'";
}

/// The run's first filmed episode: its GIF and its MP4, as the summary lists them.
void add_video(RunSection& section, const json& summary, const std::string& folder,
               const fs::path& run_dir) {
  for (const auto& video : summary.value("videos", json::array())) {
    const auto name = video.get<std::string>();
    const auto extension = fs::path(name).extension();
    if (extension == ".gif" && section.gif.empty()) {
      section.gif = folder + "/" + name;
      std::error_code unknown;
      const auto bytes = fs::file_size(run_dir / name, unknown);
      section.gif_bytes = unknown ? 0 : bytes;
    }
    if (extension == ".mp4" && section.mp4.empty()) section.mp4 = folder + "/" + name;
  }
}

/// The seed the report folder was started with (workshop.json), written now
/// if it is new; a folder of another seed is refused, its runs kept.
void check_report_seed(const fs::path& report_dir, std::uint64_t seed) {
  const fs::path record = report_dir / "workshop.json";
  if (!fs::exists(record)) {
    write_json_file(record, {{"seed", seed}});
    return;
  }
  std::uint64_t started = 0;
  try {
    started = rl::whole_number(json::parse(read_text_file(record)), "seed");
  } catch (const std::invalid_argument& error) {
    throw std::invalid_argument(record.string() + " is malformed: " + error.what());
  }
  if (started != seed) {
    throw std::invalid_argument(
        fmt::format("{} holds the workshop of seed {}: go on with --seed {}, or give another --out",
                    report_dir.string(), started, started));
  }
}

/// The command that runs (or goes on with) `exercise` in `run_dir`: an
/// interrupted run resumes from its checkpoint; any other is run as a user
/// would run it (the hyperparameter study goes on by itself in its folder, a
/// run that keeps no checkpoint starts again: the same seed, the same numbers).
std::vector<std::string> command_for(const Exercise& exercise, const fs::path& run_dir,
                                     std::uint64_t seed) {
  std::vector<std::string> argv{find_app(exercise.app).string()};
  // A video of the final policy's first evaluation episode; the study
  // compares configurations and ships no policy of its own.
  const bool films = exercise.app != "hyperparameter_study";
  if (films && resumable_run(run_dir)) {
    argv.insert(argv.end(), {"--resume", run_dir.string()});
  } else {
    argv.insert(argv.end(), exercise.args.begin(), exercise.args.end());
    argv.insert(argv.end(), {"--seed", std::to_string(seed), "--out", run_dir.string()});
  }
  if (films) argv.insert(argv.end(), {"--video", "1"});
  return argv;
}

/// The results-table row and the report section of a finished run.
void add_finished_run(Report& report, int& missed, const Exercise& exercise,
                      const fs::path& run_dir, std::uint64_t seed) {
  const json summary = json::parse(read_text_file(run_dir / "summary.json"));
  const double value = summary.at(exercise.metric).get<double>();
  const double threshold =
      exercise.threshold_key.empty()
          ? exercise.threshold
          : summary.at(exercise.threshold_key).get<double>() + exercise.threshold;
  const bool reached = exercise.report_only ||
                       (exercise.at_most ? value <= threshold + 1e-12 : value >= threshold - 1e-12);
  missed += !reached;
  const std::string target =
      exercise.report_only ? std::string("(reported as measured)")
      : exercise.at_most   ? fmt::format("= {:.3f} (reproduces the workshop)", threshold)
      : exercise.threshold_key.empty() ? fmt::format(">= {:.3f}", threshold)
                                       : fmt::format(">= {:.3f} ({} {:+.2f})", threshold,
                                                     exercise.threshold_key, exercise.threshold);
  report.rows.push_back({exercise.exercise, exercise.description, exercise.metric,
                         fmt::format("{:.4f}", value), target,
                         exercise.report_only ? "n/a"
                         : reached            ? "yes"
                                              : "no",
                         fmt::format("{:.3f}", summary.value("train_seconds", 0.0))});
  RunSection section;
  section.title = exercise.description;
  section.command =
      fmt::format("{} {} --seed {}", exercise.app, fmt::join(exercise.args, " "), seed);
  for (const char* key : {"finding", "hold_bonus"}) {
    if (summary.contains(key)) section.paragraphs.push_back(summary.at(key).get<std::string>());
  }
  for (const auto& row : summary.value("sweep", json::array())) {
    section.bullets.push_back(fmt::format("wind {}: {}", row.at("wind_strength").get<double>(),
                                          row.at("finding").get<std::string>()));
  }
  for (const auto& warning : summary.value("warnings", json::array())) {
    section.warnings.push_back(warning.at("message").get<std::string>());
  }
  for (const auto& plot : exercise.plots) {
    if (fs::exists(run_dir / plot)) section.images.push_back(exercise.name + "/" + plot);
  }
  add_video(section, summary, exercise.name, run_dir);
  report.sections.push_back(std::move(section));
}

int run(int argc, char** argv) {
  CLI::App cli{"workshop: run every exercise with its default settings and write REPORT.md"};
  std::uint64_t seed = 0;
  std::string out;
  std::vector<std::string> only;
  cli.add_option("--seed", seed, "seed of every run");
  cli.add_option("--out", out,
                 "report folder (default runs/<time>); a folder a workshop was interrupted in "
                 "is gone on with: finished runs are read back, an interrupted one resumes");
  std::vector<std::string> names;
  for (const Exercise& exercise : workshop::exercises()) names.push_back(exercise.name);
  cli.add_option("--only", only, "run only these runs (comma-separated folder names)")
      ->delimiter(',')
      ->check(CLI::IsMember(names));
  try {
    cli.parse(argc, argv);
  } catch (const CLI::ParseError& error) {
    return cli.exit(error);
  }
  fs::path report_dir = out;
  if (report_dir.empty()) report_dir = prepare_run_dir("", "workshop");
  fs::create_directories(report_dir);
  const rl::RunLock lock(report_dir);  // one workshop per folder; each app locks its own
  check_report_seed(report_dir, seed);
  install_interrupt_handlers();

  Report report;
  report.seed = seed;
  int missed = 0;
  bool interrupted = false;
  std::string interrupted_run;  // "" if the interrupt came between two runs
  for (const Exercise& exercise : workshop::exercises()) {
    if (!only.empty() && std::find(only.begin(), only.end(), exercise.name) == only.end()) continue;
    const fs::path run_dir = report_dir / exercise.name;
    interrupted = interrupted || interrupt_requested();  // between two runs, too
    if (fs::exists(run_dir / "summary.json")) {
      std::fprintf(stderr, "workshop: %s: finished before, read back\n", exercise.name.c_str());
    } else if (interrupted) {
      report.rows.push_back({exercise.exercise, exercise.description, exercise.metric,
                             "not run yet (interrupted)", "", "n/a", ""});
      continue;
    } else {
      const auto command = command_for(exercise, run_dir, seed);
      std::vector<std::string> shown;
      for (const auto& arg : command) shown.push_back(quoted(arg));
      std::fprintf(stderr, "workshop: %s: %s\n", exercise.name.c_str(),
                   fmt::format("{}", fmt::join(shown, " ")).c_str());
      // A run gone on with keeps its log so far.
      const bool goes_on = fs::exists(run_dir);
      const int status = workshop::run_app_process(command, report_dir / (exercise.name + ".log"),
                                                   /*append=*/goes_on);
      if (status != 0 || !fs::exists(run_dir / "summary.json")) {
        interrupted = status == kInterruptedStatus || interrupt_requested();
        if (interrupted) interrupted_run = exercise.name;
        report.rows.push_back(
            {exercise.exercise, exercise.description, exercise.metric,
             fmt::format("{} (see {}.log)", interrupted ? "interrupted" : "failed to run",
                         exercise.name),
             "", interrupted ? "n/a" : "no", ""});
        missed += !interrupted;
        continue;
      }
    }
    add_finished_run(report, missed, exercise, run_dir, seed);
  }

  write_file_atomically(report_dir / "REPORT.md", to_markdown(report));
  write_file_atomically(report_dir / "report.html", to_html(report));
  for (const ResultRow& row : report.rows) {
    std::printf("%s | %s: %s %s (target %s): %s\n", row.exercise.c_str(), row.run.c_str(),
                row.metric.c_str(), row.value.c_str(), row.target.c_str(), row.reached.c_str());
  }
  std::printf("workshop: report written to %s and report.html beside it\n",
              (report_dir / "REPORT.md").c_str());
  if (interrupted) {
    const std::string where =
        interrupted_run.empty()
            ? std::string("between two runs")
            : fmt::format("in {}, which keeps its work if it can (see its log)", interrupted_run);
    std::fprintf(stderr, "workshop: interrupted %s: go on with workshop --seed %llu --out %s%s\n",
                 where.c_str(), static_cast<unsigned long long>(seed),
                 quoted(report_dir.string()).c_str(),
                 only.empty() ? "" : fmt::format(" --only {}", fmt::join(only, ",")).c_str());
    return kInterruptedStatus;
  }
  if (missed > 0) std::fprintf(stderr, "workshop: %d run(s) missed their target\n", missed);
  return missed == 0 ? 0 : 2;
}

}  // namespace
}  // namespace rl::app

int main(int argc, char** argv) {
  return rl::app::guarded_main("workshop", [&] { return rl::app::run(argc, argv); });
}
