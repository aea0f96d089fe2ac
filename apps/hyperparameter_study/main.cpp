// hyperparameter_study: exercise 5. `--config workshop` compares the
// workshop's four DQN configurations on CartPole-v1, on one seed as the
// workshop does and then over many seeds with interquartile means, bootstrap
// confidence intervals and probabilities of improvement
// (apps/hyperparameter_study/workshop_mode.hpp). `--study FILE.yaml` tunes any
// app with a sampler, a pruner and a shared storage
// (apps/hyperparameter_study/study_mode.hpp).

#include <CLI/CLI.hpp>

#include "apps/common/app.hpp"
#include "apps/hyperparameter_study/study_mode.hpp"
#include "apps/hyperparameter_study/workshop_mode.hpp"
#include "rl/interrupt.hpp"

int main(int argc, char** argv) {
  using namespace rl::app;
  return guarded_main("hyperparameter_study", [&] {
    CLI::App cli{
        "hyperparameter_study: the workshop's four DQN configurations judged over seeds, or a "
        "study that tunes any app"};
    std::string config = "workshop";
    study::WorkshopOptions options;
    std::string out;
    auto* config_option =
        cli.add_option("--config", config, "the study to run: workshop (exercise 5)")
            ->check(CLI::IsMember({"workshop"}));
    study::StudyOptions study_options;
    std::string study_file;
    cli.add_option("--study", study_file, "a study file: tune an app (see README)")
        ->check(CLI::ExistingFile)
        ->excludes(config_option);
    cli.add_option("--stale-after", study_options.stale_after_seconds,
                   "seconds without a worker's heartbeat before its trial is failed and retried")
        ->check(CLI::PositiveNumber);
    cli.add_option("--storage", study_options.storage,
                   "the study's storage: a SQLite file or sqlite:/// URL (default "
                   "<out>/study.db), or postgresql://user:password@host:port/database for "
                   "workers on several machines; several commands with one storage share the "
                   "study");
    cli.add_option("--seeds", options.seeds, "seeds per configuration, from --seed on")
        ->check(CLI::PositiveNumber);
    cli.add_option("--seed", options.first_seed,
                   "the first seed, whose run is the single-seed comparison");
    cli.add_option("--episodes", options.episodes, "training episodes per run")
        ->check(CLI::PositiveNumber);
    cli.add_option("--eval-episodes", options.eval_episodes, "evaluation episodes per run")
        ->check(CLI::PositiveNumber);
    cli.add_option("--workers", options.workers, "processes running trials side by side")
        ->check(CLI::PositiveNumber);
    cli.add_option("--resamples", options.resamples, "bootstrap resamples per interval")
        ->check(CLI::PositiveNumber);
    cli.add_option("--out", out,
                   "study folder (default runs/hyperparameter_study/<time>); "
                   "trials already in it are read, not run again");
    try {
      cli.parse(argc, argv);
    } catch (const CLI::ParseError& error) {
      return cli.exit(error);
    }
    options.out = prepare_run_dir(out, "hyperparameter_study");
    rl::install_interrupt_handlers();
    if (!study_file.empty()) {
      study_options.study_file = study_file;
      study_options.workers = options.workers;
      study_options.out = options.out;
      const auto summary = study::run_study_mode(study_options);
      return summary.value("interrupted", false) ? rl::kInterruptedStatus : 0;
    }
    const auto summary = study::run_workshop_mode(options);
    return summary.value("interrupted", false) ? rl::kInterruptedStatus : 0;
  });
}
