#include "rl/study/storage.hpp"

#include <gtest/gtest.h>
#include <signal.h>
#include <sqlite3.h>
#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <limits>
#include <map>
#include <set>
#include <thread>

#include "rl/study/heartbeat.hpp"
#include "rl/study/sampler.hpp"
#include "tests/support/postgres.hpp"
#include "tests/support/scratch.hpp"

namespace rl::study {
namespace {

namespace fs = std::filesystem;

constexpr double kNan = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

/// A path for a new database: no file, no -wal, no -shm.
std::string fresh_db(const std::string& name) {
  const auto path = testing::scratch_path("storage_test", name).string();
  for (const char* suffix : {"", "-wal", "-shm"}) fs::remove(path + suffix);
  return path;
}

nlohmann::json study_spec(double lr_high = 0.1) {
  return {{"objective", "eval_mean_return"},
          {"params", {{"lr", {{"type", "float"}, {"low", 1e-5}, {"high", lr_high}}}}}};
}

/// The first column of the first row of `sql`, run on `path` (created if
/// missing) outside the storage; "" for no row or NULL.
std::string raw_sql(const std::string& path, const std::string& sql) {
  sqlite3* opened = nullptr;
  const int rc =
      sqlite3_open_v2(path.c_str(), &opened, SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE, nullptr);
  std::unique_ptr<sqlite3, int (*)(sqlite3*)> db(opened, sqlite3_close);
  if (rc != SQLITE_OK) throw std::runtime_error("raw_sql: cannot open " + path);
  sqlite3_busy_timeout(db.get(), 10'000);
  sqlite3_stmt* prepared = nullptr;
  if (sqlite3_prepare_v2(db.get(), sql.c_str(), -1, &prepared, nullptr) != SQLITE_OK) {
    throw std::runtime_error("raw_sql: " + sql + ": " + sqlite3_errmsg(db.get()));
  }
  std::unique_ptr<sqlite3_stmt, int (*)(sqlite3_stmt*)> statement(prepared, sqlite3_finalize);
  std::string text;
  const int step = sqlite3_step(statement.get());
  if (step == SQLITE_ROW) {
    if (const auto* column = sqlite3_column_text(statement.get(), 0)) {
      text = reinterpret_cast<const char*>(column);
    }
  } else if (step != SQLITE_DONE) {
    throw std::runtime_error("raw_sql: " + sql + ": " + sqlite3_errmsg(db.get()));
  }
  return text;
}

using testing::fresh_postgres;
using testing::postgres_server;
using testing::raw_postgres;

enum class Backend { kSqlite, kPostgres };

/// The storage's rules, checked on each database: every test here runs once on
/// a SQLite file and once on a PostgreSQL database (skipped without a server).
class StudyStorage_Unit : public ::testing::TestWithParam<Backend> {
 protected:
  void SetUp() override {
    if (GetParam() == Backend::kPostgres && postgres_server().empty()) {
      GTEST_SKIP() << "no PostgreSQL server: ctest starts one and sets RL_TEST_POSTGRES";
    }
  }
  bool postgres() const { return GetParam() == Backend::kPostgres; }
  /// The URL of a new, empty storage.
  std::string fresh(const std::string& name) const {
    return postgres() ? fresh_postgres(name) : fresh_db(name + ".db");
  }
  std::string raw(const std::string& url, const std::string& sql) const {
    return postgres() ? raw_postgres(url, sql) : raw_sql(url, sql);
  }
  /// Moves a trial's heartbeat an hour back, as if its worker had died then.
  void age_heartbeat(const std::string& url, std::int64_t trial_id) const {
    raw(url, "UPDATE trials SET heartbeat = heartbeat - 3600 WHERE trial_id = " +
                 std::to_string(trial_id));
  }
  /// SQLite's integrity check; PostgreSQL checks its own pages, so there: no
  /// trial or value without its study or trial.
  bool intact(const std::string& url) const {
    if (!postgres()) return raw_sql(url, "PRAGMA integrity_check") == "ok";
    return raw_postgres(url,
                        "SELECT (SELECT COUNT(*) FROM trials WHERE study_id NOT IN "
                        "(SELECT study_id FROM studies)) + (SELECT COUNT(*) FROM "
                        "intermediate_values WHERE trial_id NOT IN (SELECT trial_id FROM "
                        "trials))") == "0";
  }
};

INSTANTIATE_TEST_SUITE_P(Databases, StudyStorage_Unit,
                         ::testing::Values(Backend::kSqlite, Backend::kPostgres),
                         [](const ::testing::TestParamInfo<Backend>& param) {
                           return param.param == Backend::kSqlite ? "sqlite" : "postgres";
                         });

/// Proposes {"seen": how many trials the history holds}: a trial started
/// under the study's lock sees exactly the trials numbered before it.
Params sample_seen(const std::vector<Trial>& history) {
  return {{"seen", static_cast<int>(history.size())}};
}

/// A sampler that must not be called.
Params sample_never(const std::vector<Trial>& /*history*/) {
  throw std::logic_error("the sampler was called");
}

template <typename Exception>
std::string message_of(const std::function<void()>& call) {
  try {
    call();
  } catch (const Exception& error) {
    return error.what();
  }
  ADD_FAILURE() << "no exception";
  return "";
}

double now_seconds() {
  return std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count();
}

TEST_P(StudyStorage_Unit, OpenStudyCreatesReopensAndRefusesAnotherDirectionOrSpec) {
  const auto path = fresh("open_study");
  auto storage = open_storage(path);
  const int id = storage->open_study("alpha", Direction::kMaximize, study_spec());
  EXPECT_EQ(storage->open_study("alpha", Direction::kMaximize, study_spec()), id);
  EXPECT_EQ(open_storage(path)->open_study("alpha", Direction::kMaximize, study_spec()),
            id);  // another connection, the same study
  const int beta = storage->open_study("beta", Direction::kMinimize, study_spec(0.2));
  EXPECT_NE(beta, id);

  const auto direction = message_of<std::invalid_argument>(
      [&] { storage->open_study("alpha", Direction::kMinimize, study_spec()); });
  EXPECT_NE(direction.find("maximize, not minimize"), std::string::npos) << direction;

  const auto spec = message_of<std::invalid_argument>(
      [&] { storage->open_study("alpha", Direction::kMaximize, study_spec(0.2)); });
  EXPECT_NE(spec.find("/params/lr/high (stored 0.1, given 0.2)"), std::string::npos) << spec;
  auto extra = study_spec();
  extra["seeds"] = 5;
  const auto added = message_of<std::invalid_argument>(
      [&] { storage->open_study("alpha", Direction::kMaximize, extra); });
  EXPECT_NE(added.find("/seeds (given 5, not stored)"), std::string::npos) << added;

  EXPECT_THROW(storage->open_study("", Direction::kMaximize, study_spec()), std::invalid_argument);
  EXPECT_THROW(storage->start_trial(beta + 100, "w", 10, sample_seen), std::invalid_argument);
  EXPECT_THROW(storage->trials(beta + 100), std::invalid_argument);
}

TEST_P(StudyStorage_Unit, StartTrialNumbersTrialsAndSamplesFromTheHistory) {
  const auto path = fresh("numbers");
  auto storage = open_storage(path);
  const int study = storage->open_study("s", Direction::kMinimize, study_spec());
  const int other = storage->open_study("other", Direction::kMinimize, study_spec());
  for (int i = 0; i < 3; ++i) {
    const auto trial = storage->start_trial(study, "w", 10, [&](const std::vector<Trial>& history) {
      EXPECT_EQ(history.size(), static_cast<std::size_t>(i));
      for (std::size_t j = 0; j < history.size(); ++j) {
        EXPECT_EQ(history[j].number, static_cast<int>(j));
        EXPECT_EQ(history[j].state, TrialState::kComplete);
        EXPECT_EQ(history[j].value, 10.0 * static_cast<double>(j));
        EXPECT_EQ(history[j].intermediate_values.at(7), 1.0 * static_cast<double>(j));
      }
      return sample_seen(history);
    });
    ASSERT_TRUE(trial);
    EXPECT_EQ(trial->trial.number, i);
    EXPECT_EQ(trial->trial.state, TrialState::kRunning);
    storage->report(trial->id, 7, 1.0 * i);
    storage->finish(trial->id, TrialState::kComplete, 10.0 * i);
  }
  // Numbers are per study.
  EXPECT_EQ(storage->start_trial(other, "w", 10, sample_seen)->trial.number, 0);
  EXPECT_EQ(storage->trials(study).size(), 3u);
}

TEST_P(StudyStorage_Unit, BudgetCountsCompletePrunedAndRunningButNotFail) {
  const auto path = fresh("budget");
  auto storage = open_storage(path);
  const int study = storage->open_study("s", Direction::kMaximize, study_spec());
  const auto t0 = storage->start_trial(study, "w", 3, sample_seen);
  const auto t1 = storage->start_trial(study, "w", 3, sample_seen);
  const auto t2 = storage->start_trial(study, "w", 3, sample_seen);
  storage->finish(t0->id, TrialState::kComplete, 1.0);
  storage->finish(t1->id, TrialState::kPruned, std::nullopt);
  EXPECT_FALSE(storage->start_trial(study, "w", 3, sample_never));  // 2 finished + 1 running
  storage->finish(t2->id, TrialState::kFail, std::nullopt);
  const auto t3 = storage->start_trial(study, "w", 3, sample_seen);
  ASSERT_TRUE(t3);
  EXPECT_EQ(t3->trial.number, 3);
  EXPECT_FALSE(storage->start_trial(study, "w", 3, sample_never));
  EXPECT_FALSE(storage->start_trial(study, "w", 0, sample_never));
  EXPECT_TRUE(storage->start_trial(study, "w", 4, sample_seen));
  EXPECT_THROW(storage->start_trial(study, "w", -1, sample_seen), std::invalid_argument);
  EXPECT_EQ(storage->trials(study).size(), 5u);
}

TEST_P(StudyStorage_Unit, ASamplerThatThrowsStartsNothing) {
  const auto path = fresh("sampler_throws");
  auto storage = open_storage(path);
  const int study = storage->open_study("s", Direction::kMaximize, study_spec());
  storage->start_trial(study, "w", 10, sample_seen);
  EXPECT_THROW(storage->start_trial(study, "w", 10,
                                    [](const std::vector<Trial>&) -> Params {
                                      throw GridExhausted("no point left");
                                    }),
               GridExhausted);
  EXPECT_EQ(storage->trials(study).size(), 1u);
  EXPECT_EQ(storage->start_trial(study, "w", 10, sample_seen)->trial.number, 1);
}

TEST_P(StudyStorage_Unit, ParamsValuesAndTimesRoundTripExactly) {
  const auto path = fresh("round_trip");
  const Params params = {
      {"lr", 0.1 + 0.2},
      {"third", 1.0 / 3.0},
      {"tiny", 5e-324},  // the smallest subnormal
      {"one", 1.0},
      {"negative_zero", -0.0},
      {"layers", 3},
      {"big", std::int64_t{9007199254740993}},  // 2^53 + 1: no double holds it
      {"activation", "relu"},
      {"dueling", true},
      {"hidden", nlohmann::json::array({64, 128})},
      {"mixed", nlohmann::json::array({0.25, "x", false})},
  };
  const double before = now_seconds();
  std::int64_t id = 0;
  {
    auto storage = open_storage(path);
    const int study = storage->open_study("s", Direction::kMaximize, study_spec());
    const auto trial = storage->start_trial(study, "host:42", 10,
                                            [&](const std::vector<Trial>&) { return params; });
    id = trial->id;
    EXPECT_EQ(trial->trial.params, params);
    storage->report(id, 0, 0.1 + 0.2);
    storage->report(id, 1, kNan);
    storage->report(id, 2, -kInf);
    storage->report(id, 3, kInf);
    storage->report(id, std::int64_t{1} << 40, 4.9e-324);
    storage->report(id, 4, -0.0);
    storage->set_run_dir(id, "trials/0000");
    storage->finish(id, TrialState::kComplete, 0.1 + 0.2);
  }
  const double after = now_seconds();
  auto storage = open_storage(path);  // read back through a new connection
  const auto trials = storage->trials(storage->open_study("s", Direction::kMaximize, study_spec()));
  ASSERT_EQ(trials.size(), 1u);
  const auto& stored = trials[0];
  EXPECT_EQ(stored.id, id);
  EXPECT_EQ(stored.trial.params, params);
  const auto& p = stored.trial.params;
  EXPECT_EQ(p.at("lr").get<double>(), 0.1 + 0.2);
  EXPECT_NE(p.at("lr").get<double>(), 0.3);  // so the line above tests all 17 digits
  EXPECT_EQ(p.at("third").get<double>(), 1.0 / 3.0);
  EXPECT_EQ(p.at("tiny").get<double>(), 5e-324);
  EXPECT_TRUE(p.at("one").is_number_float());
  EXPECT_TRUE(std::signbit(p.at("negative_zero").get<double>()));
  EXPECT_TRUE(p.at("layers").is_number_integer());
  EXPECT_EQ(p.at("big").get<std::int64_t>(), std::int64_t{9007199254740993});
  EXPECT_EQ(p.at("activation"), "relu");
  EXPECT_EQ(p.at("dueling"), true);
  EXPECT_EQ(p.at("hidden"), nlohmann::json::array({64, 128}));

  EXPECT_EQ(stored.trial.state, TrialState::kComplete);
  ASSERT_TRUE(stored.trial.value);
  EXPECT_EQ(*stored.trial.value, 0.1 + 0.2);
  const auto& iv = stored.trial.intermediate_values;
  ASSERT_EQ(iv.size(), 6u);
  EXPECT_EQ(iv.at(0), 0.1 + 0.2);
  EXPECT_TRUE(std::isnan(iv.at(1)));
  EXPECT_EQ(iv.at(2), -kInf);
  EXPECT_EQ(iv.at(3), kInf);
  EXPECT_EQ(iv.at(std::int64_t{1} << 40), 4.9e-324);
  EXPECT_EQ(iv.at(4), 0.0);
  // SQLite's REAL column loses the sign of zero (documented); PostgreSQL keeps it.
  EXPECT_EQ(std::signbit(iv.at(4)), postgres());

  EXPECT_EQ(stored.worker, "host:42");
  EXPECT_EQ(stored.run_dir, "trials/0000");
  EXPECT_FALSE(stored.retry_of);
  EXPECT_GE(stored.started, before);
  EXPECT_LE(stored.started, stored.heartbeat);
  EXPECT_LE(stored.heartbeat, stored.finished);
  EXPECT_LE(stored.finished, after);
}

TEST_P(StudyStorage_Unit, ReportingAStepTwiceKeepsTheFirstAndReportsAreHeartbeats) {
  const auto path = fresh("report_twice");
  auto storage = open_storage(path);
  const int study = storage->open_study("s", Direction::kMaximize, study_spec());
  const auto trial = storage->start_trial(study, "w", 10, sample_seen);
  storage->report(trial->id, 5, 1.5);
  storage->report(trial->id, 5, 2.5);
  storage->report(trial->id, 6, kNan);
  storage->report(trial->id, 6, 3.0);  // a NaN was reported first: it stays
  const auto first_beat = storage->trials(study)[0].heartbeat;
  std::this_thread::sleep_for(std::chrono::milliseconds(20));
  storage->report(trial->id, 7, 4.0);
  const auto reported = storage->trials(study)[0];
  EXPECT_EQ(reported.trial.intermediate_values.at(5), 1.5);
  EXPECT_TRUE(std::isnan(reported.trial.intermediate_values.at(6)));
  EXPECT_GT(reported.heartbeat, first_beat);
  std::this_thread::sleep_for(std::chrono::milliseconds(20));
  storage->heartbeat(trial->id);
  EXPECT_GT(storage->trials(study)[0].heartbeat, reported.heartbeat);
}

TEST_P(StudyStorage_Unit, AHeartbeatThreadMayShareTheStorageWithTheTrial) {
  const auto path = fresh("threads");
  auto storage = open_storage(path);
  const int study = storage->open_study("s", Direction::kMaximize, study_spec());
  const auto trial = storage->start_trial(study, "w", 10, sample_seen);
  std::atomic<bool> done{false};
  std::string thread_error;
  std::thread beats([&] {
    try {
      while (!done) storage->heartbeat(trial->id);
    } catch (const std::exception& error) {
      thread_error = error.what();
    }
  });
  for (int step = 0; step < 200; ++step) storage->report(trial->id, step, 1.0 * step);
  done = true;
  beats.join();
  EXPECT_EQ(thread_error, "");
  EXPECT_EQ(storage->trials(study)[0].trial.intermediate_values.size(), 200u);
}

/// Polls `done` until it holds or ten seconds pass; whether it held.
bool eventually(const std::function<bool()>& done) {
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(10);
  while (!done()) {
    if (std::chrono::steady_clock::now() > deadline) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  return true;
}

TEST_P(StudyStorage_Unit, AHeartbeatBeatsUntilDestroyedAndStopsQuietlyWhenItsTrialIsTaken) {
  const auto url = fresh("heartbeat");
  auto storage = open_storage(url);
  const int study = storage->open_study("s", Direction::kMaximize, study_spec());
  const auto trial = storage->start_trial(study, "w", 10, sample_seen);
  const double first_beat = storage->trials(study)[0].heartbeat;
  Heartbeat heartbeat(url, trial->id, 0.01);
  ASSERT_TRUE(eventually([&] { return heartbeat.beats() >= 3; }));
  EXPECT_GT(storage->trials(study)[0].heartbeat, first_beat);
  // The trial reports beside its beats, on its own connection.
  for (int step = 0; step < 20; ++step) storage->report(trial->id, step, 1.0 * step);
  EXPECT_FALSE(heartbeat.lost());
  // Another worker fails it (as fail_stale_trials does): the beats end there.
  storage->finish(trial->id, TrialState::kFail, std::nullopt);
  ASSERT_TRUE(eventually([&] { return heartbeat.lost(); }));
  const int beats = heartbeat.beats();
  std::this_thread::sleep_for(std::chrono::milliseconds(50));
  EXPECT_EQ(heartbeat.beats(), beats);
  EXPECT_EQ(heartbeat.last_error(), "");
  EXPECT_EQ(storage->trials(study)[0].trial.state, TrialState::kFail);
}

TEST(Heartbeat_Unit, AFailedBeatIsTriedAgainAndNeverTakesItsWorkerDown) {
  // A storage that cannot be opened: every beat fails, none is lost.
  const auto missing = testing::scratch_path("storage_test", "no_such_folder") / "study.db";
  fs::remove_all(missing.parent_path());
  Heartbeat heartbeat(missing.string(), 1, 0.01);
  ASSERT_TRUE(eventually([&] { return !heartbeat.last_error().empty(); }));
  EXPECT_NE(heartbeat.last_error().find(missing.string()), std::string::npos)
      << heartbeat.last_error();
  EXPECT_EQ(heartbeat.beats(), 0);
  // Once the storage and its trial are there, the beats reach them.
  fs::create_directories(missing.parent_path());
  auto storage = open_storage(missing.string());
  const int study = storage->open_study("s", Direction::kMaximize, study_spec());
  const auto trial = storage->start_trial(study, "w", 10, sample_seen);
  ASSERT_EQ(trial->id, 1);
  const double first_beat = storage->trials(study)[0].heartbeat;
  ASSERT_TRUE(eventually([&] { return storage->trials(study)[0].heartbeat > first_beat; }));
  EXPECT_GT(heartbeat.beats(), 0);
  EXPECT_FALSE(heartbeat.lost());
}

TEST(Heartbeat_Unit, RefusesAnIntervalThatIsNotPositiveAndStopsAtOnceWhenDestroyed) {
  for (double interval : {0.0, -1.0, kNan, kInf}) {
    EXPECT_THROW(Heartbeat("unused.db", 1, interval), std::invalid_argument) << interval;
  }
  // An hour between beats: the destructor does not wait for the first.
  const auto started = std::chrono::steady_clock::now();
  { Heartbeat hourly(fresh_db("hourly.db"), 1, 3600); }
  EXPECT_LT(std::chrono::steady_clock::now() - started, std::chrono::seconds(60));
}

TEST_P(StudyStorage_Unit, FinishNeedsARunningTrialAndAValueThatFitsTheState) {
  const auto path = fresh("finish");
  auto storage = open_storage(path);
  const int study = storage->open_study("s", Direction::kMaximize, study_spec());
  const auto complete = storage->start_trial(study, "w", 10, sample_seen);
  EXPECT_THROW(storage->finish(complete->id, TrialState::kComplete, std::nullopt),
               std::invalid_argument);
  EXPECT_THROW(storage->finish(complete->id, TrialState::kRunning, 1.0), std::invalid_argument);
  EXPECT_THROW(storage->finish(complete->id, TrialState::kFail, 1.0), std::invalid_argument);
  EXPECT_THROW(storage->finish(complete->id + 100, TrialState::kComplete, 1.0),
               std::invalid_argument);
  storage->finish(complete->id, TrialState::kComplete, 2.0);
  const auto again = message_of<TrialNotRunning>(
      [&] { storage->finish(complete->id, TrialState::kComplete, 3.0); });
  EXPECT_NE(again.find("it is COMPLETE, not RUNNING"), std::string::npos) << again;
  EXPECT_THROW(storage->finish(complete->id, TrialState::kFail, std::nullopt), std::logic_error);
  EXPECT_THROW(storage->report(complete->id, 0, 1.0), TrialNotRunning);
  EXPECT_THROW(storage->heartbeat(complete->id), TrialNotRunning);
  EXPECT_THROW(storage->heartbeat(complete->id + 100), std::invalid_argument);
  EXPECT_THROW(storage->set_run_dir(complete->id + 100, "x"), std::invalid_argument);
  storage->set_run_dir(complete->id, "after/the/end");  // allowed in any state

  const auto pruned = storage->start_trial(study, "w", 10, sample_seen);
  storage->report(pruned->id, 1, 0.5);
  storage->report(pruned->id, 2, 0.25);
  storage->finish(pruned->id, TrialState::kPruned, std::nullopt);  // takes step 2's value
  const auto pruned_empty = storage->start_trial(study, "w", 10, sample_seen);
  storage->finish(pruned_empty->id, TrialState::kPruned, std::nullopt);
  const auto nan = storage->start_trial(study, "w", 10, sample_seen);
  storage->finish(nan->id, TrialState::kComplete, kNan);
  const auto failed = storage->start_trial(study, "w", 10, sample_seen);
  storage->finish(failed->id, TrialState::kFail, std::nullopt);

  const auto trials = storage->trials(study);
  ASSERT_EQ(trials.size(), 5u);
  EXPECT_EQ(trials[0].trial.value, 2.0);
  EXPECT_EQ(trials[0].run_dir, "after/the/end");
  EXPECT_EQ(trials[1].trial.state, TrialState::kPruned);
  EXPECT_EQ(trials[1].trial.value, 0.25);
  EXPECT_EQ(trials[2].trial.state, TrialState::kPruned);
  EXPECT_FALSE(trials[2].trial.value);
  EXPECT_EQ(trials[3].trial.state, TrialState::kComplete);
  ASSERT_TRUE(trials[3].trial.value);
  EXPECT_TRUE(std::isnan(*trials[3].trial.value));
  EXPECT_EQ(trials[4].trial.state, TrialState::kFail);
  EXPECT_FALSE(trials[4].trial.value);
  EXPECT_GT(trials[4].finished, 0.0);
}

TEST_P(StudyStorage_Unit, AStaleTrialFailsAndItsParamsAreRetriedOnce) {
  const auto path = fresh("stale");
  auto storage = open_storage(path);
  const int study = storage->open_study("s", Direction::kMaximize, study_spec());
  const auto dead = storage->start_trial(study, "dead", 10, [](const std::vector<Trial>&) {
    return Params{{"lr", 0.1 + 0.2}};
  });
  const auto alive = storage->start_trial(study, "alive", 10, sample_seen);
  age_heartbeat(path, dead->id);

  EXPECT_EQ(storage->fail_stale_trials(study, /*stale_after_seconds=*/60), std::vector<int>{0});
  EXPECT_EQ(storage->fail_stale_trials(study, 60), std::vector<int>{});
  EXPECT_THROW(storage->fail_stale_trials(study, -1), std::invalid_argument);
  {
    const auto trials = storage->trials(study);
    EXPECT_EQ(trials[0].trial.state, TrialState::kFail);
    EXPECT_GT(trials[0].finished, 0.0);
    EXPECT_EQ(trials[1].trial.state, TrialState::kRunning);  // its heartbeat is fresh
  }
  // The dead worker wakes up: everything it does is refused.
  EXPECT_THROW(storage->heartbeat(dead->id), TrialNotRunning);
  EXPECT_THROW(storage->report(dead->id, 0, 1.0), TrialNotRunning);
  EXPECT_THROW(storage->finish(dead->id, TrialState::kComplete, 1.0), TrialNotRunning);
  storage->heartbeat(alive->id);

  const auto retry = storage->start_trial(study, "w", 10, sample_never);
  ASSERT_TRUE(retry);
  EXPECT_EQ(retry->trial.number, 2);
  EXPECT_EQ(retry->retry_of, 0);
  EXPECT_EQ(retry->trial.params, dead->trial.params);
  EXPECT_EQ(retry->trial.params.at("lr").get<double>(), 0.1 + 0.2);
  const auto fresh = storage->start_trial(study, "w", 10, sample_seen);  // retried only once
  EXPECT_FALSE(fresh->retry_of);
  EXPECT_EQ(fresh->trial.params.at("seen"), 3);

  // A retry that goes stale too is failed for good.
  age_heartbeat(path, retry->id);
  EXPECT_EQ(storage->fail_stale_trials(study, 60), std::vector<int>{2});
  const auto after_retry = storage->start_trial(study, "w", 10, sample_seen);
  EXPECT_FALSE(after_retry->retry_of);
  EXPECT_EQ(after_retry->trial.params.at("seen"), 4);

  const auto trials = storage->trials(study);
  ASSERT_EQ(trials.size(), 5u);
  EXPECT_EQ(trials[2].retry_of, 0);  // read back, not just returned
}

TEST_P(StudyStorage_Unit, ARetryCountsTowardTheBudgetAndItsFailDoesNot) {
  const auto path = fresh("retry_budget");
  auto storage = open_storage(path);
  const int study = storage->open_study("s", Direction::kMaximize, study_spec());
  const auto dead = storage->start_trial(study, "dead", 2, sample_seen);
  age_heartbeat(path, dead->id);
  storage->fail_stale_trials(study, 60);
  const auto retry = storage->start_trial(study, "w", 2, sample_never);
  const auto second = storage->start_trial(study, "w", 2, sample_seen);
  ASSERT_TRUE(retry && second);
  EXPECT_EQ(retry->retry_of, 0);
  EXPECT_FALSE(second->retry_of);
  EXPECT_FALSE(storage->start_trial(study, "w", 2, sample_never));
  storage->finish(retry->id, TrialState::kComplete, 1.0);
  storage->finish(second->id, TrialState::kComplete, 2.0);
  EXPECT_FALSE(storage->start_trial(study, "w", 2, sample_never));
  EXPECT_EQ(storage->trials(study).size(), 3u);  // FAIL, its retry, one more
}

TEST_P(StudyStorage_Unit, APausedTrialIsResumedFirstUnderItsOwnNumberAndNeverGoesStale) {
  const auto path = fresh("pause");
  auto storage = open_storage(path);
  const int study = storage->open_study("s", Direction::kMaximize, study_spec());
  const auto first = storage->start_trial(study, "w1", 3, sample_seen);
  const auto second = storage->start_trial(study, "w2", 3, sample_seen);
  storage->report(second->id, 1, 0.25);
  storage->set_run_dir(second->id, "trials/1");
  storage->pause(second->id);
  storage->pause(first->id);
  EXPECT_THROW(storage->pause(first->id), TrialNotRunning) << "paused twice";
  EXPECT_THROW(storage->report(first->id, 1, 1.0), TrialNotRunning);
  EXPECT_THROW(storage->heartbeat(first->id), TrialNotRunning);
  EXPECT_THROW(storage->finish(first->id, TrialState::kComplete, 1.0), TrialNotRunning);
  EXPECT_THROW(storage->pause(first->id + second->id + 100), std::invalid_argument);
  {
    const auto trials = storage->trials(study);
    ASSERT_EQ(trials.size(), 2u);
    EXPECT_TRUE(trials[0].paused && trials[1].paused);
    EXPECT_EQ(trials[0].trial.state, TrialState::kRunning);
  }
  // A paused trial whose heartbeat is old is not stale: its worker left it on purpose.
  age_heartbeat(path, first->id);
  EXPECT_EQ(storage->fail_stale_trials(study, 60), std::vector<int>{});

  // Resumed first, the smaller number first, even with the budget reached.
  const auto resumed = storage->start_trial(study, "w3", 2, sample_never);
  ASSERT_TRUE(resumed);
  EXPECT_EQ(resumed->id, first->id);
  EXPECT_EQ(resumed->trial.number, 0);
  EXPECT_EQ(resumed->trial.params, first->trial.params);
  EXPECT_EQ(resumed->worker, "w3");
  EXPECT_FALSE(resumed->paused);
  EXPECT_TRUE(resumed->resumed);
  EXPECT_FALSE(storage->trials(study)[0].resumed) << "resumed is start_trial's word alone";
  EXPECT_DOUBLE_EQ(resumed->started, first->started);
  const auto again = storage->start_trial(study, "w4", 2, sample_never);
  ASSERT_TRUE(again);
  EXPECT_EQ(again->trial.number, 1);
  EXPECT_EQ(again->run_dir, "trials/1");
  EXPECT_EQ(again->trial.intermediate_values, (std::map<std::int64_t, double>{{1, 0.25}}));
  EXPECT_FALSE(storage->start_trial(study, "w5", 2, sample_never)) << "a paused trial counted";

  // Resumed trials are running again: they beat, report, finish and can go stale.
  storage->heartbeat(resumed->id);
  storage->report(again->id, 2, 0.5);
  storage->finish(resumed->id, TrialState::kComplete, 1.0);
  age_heartbeat(path, again->id);
  EXPECT_EQ(storage->fail_stale_trials(study, 60), std::vector<int>{1});
  const auto trials = storage->trials(study);
  EXPECT_EQ(trials[0].trial.state, TrialState::kComplete);
  EXPECT_EQ(trials[1].trial.state, TrialState::kFail);
  EXPECT_EQ(trials[1].trial.intermediate_values.size(), 2u);
}

TEST_P(StudyStorage_Unit, AVersionOneStorageIsUpgradedInPlace) {
  const auto path = fresh("upgrade");
  {
    auto storage = open_storage(path);
    const int study = storage->open_study("s", Direction::kMaximize, study_spec());
    const auto trial = storage->start_trial(study, "w", 5, sample_seen);
    storage->finish(trial->id, TrialState::kComplete, 2.5);
    storage->start_trial(study, "w", 5, sample_seen);
  }
  // What version 1 wrote: no paused column.
  raw(path, "ALTER TABLE trials DROP COLUMN paused");
  raw(path, postgres() ? "UPDATE rl_schema SET version = 1" : "PRAGMA user_version = 1");

  auto storage = open_storage(path);
  EXPECT_EQ(raw(path, postgres() ? "SELECT version FROM rl_schema" : "PRAGMA user_version"), "2");
  const int study = storage->open_study("s", Direction::kMaximize, study_spec());
  auto trials = storage->trials(study);
  ASSERT_EQ(trials.size(), 2u);
  EXPECT_EQ(trials[0].trial.value, 2.5);
  EXPECT_FALSE(trials[1].paused);
  storage->pause(trials[1].id);
  EXPECT_TRUE(storage->trials(study)[1].paused);
}

TEST(SqliteStorage_Unit, UsesAWalJournalAndAVersionedSchemaAndRefusesOtherFiles) {
  const auto path = fresh_db("schema.db");
  open_sqlite_storage(path)->open_study("s", Direction::kMaximize, study_spec());
  EXPECT_EQ(raw_sql(path, "PRAGMA journal_mode"), "wal");
  EXPECT_EQ(raw_sql(path, "PRAGMA user_version"), "2");
  EXPECT_EQ(raw_sql(path,
                    "SELECT group_concat(name) FROM (SELECT name FROM sqlite_master "
                    "WHERE type = 'table' ORDER BY name)"),
            "intermediate_values,retry_queue,studies,trials");
  open_sqlite_storage(path);  // an existing storage opens again

  raw_sql(path, "PRAGMA user_version = 3");
  const auto newer = message_of<std::runtime_error>([&] { open_sqlite_storage(path); });
  EXPECT_NE(newer.find(path), std::string::npos) << newer;
  EXPECT_NE(newer.find("schema version 3 is newer"), std::string::npos) << newer;

  const auto foreign = fresh_db("foreign.db");
  raw_sql(foreign, "CREATE TABLE studies(study_id INTEGER PRIMARY KEY, study_name TEXT)");
  const auto not_ours = message_of<std::runtime_error>([&] { open_sqlite_storage(foreign); });
  EXPECT_NE(not_ours.find("not a study storage"), std::string::npos) << not_ours;

  const auto text = fresh_db("text.db");
  std::ofstream(text) << std::string(4096, 'x');
  const auto not_db = message_of<std::runtime_error>([&] { open_sqlite_storage(text); });
  EXPECT_NE(not_db.find(text), std::string::npos) << not_db;
  EXPECT_NE(not_db.find("file is not a database"), std::string::npos) << not_db;

  const std::string nowhere = "/nonexistent-rl-folder/study.db";
  const auto missing = message_of<std::runtime_error>([&] { open_sqlite_storage(nowhere); });
  EXPECT_NE(missing.find(nowhere), std::string::npos) << missing;
  EXPECT_NE(missing.find("unable to open database file"), std::string::npos) << missing;
}

// --- Worker processes. A child never inherits an open connection (the parent
// closes its own before fork()) and leaves with _exit(), running no destructor
// of the parent's objects.

/// Runs `body` in a child process whose exit status is what it returns.
pid_t spawn(const std::function<int()>& body) {
  const pid_t pid = fork();
  if (pid < 0) throw std::runtime_error("fork failed");
  if (pid == 0) _exit(body());
  return pid;
}

/// Waits for a child and returns its exit status (-signal if killed).
int wait_for(pid_t pid) {
  int status = 0;
  if (waitpid(pid, &status, 0) != pid) return -1000;
  return WIFEXITED(status) ? WEXITSTATUS(status) : -WTERMSIG(status);
}

constexpr int kBudget = 40;
constexpr const char* kStudy = "shared";

/// A worker's loop: start a trial, report three steps, finish it, until the
/// budget is reached. 0 on success; 1, with the error on stderr, otherwise.
int run_worker(const std::string& path, const std::string& worker) {
  try {
    auto storage = open_storage(path);
    const int study = storage->open_study(kStudy, Direction::kMaximize, study_spec());
    while (const auto trial = storage->start_trial(study, worker, kBudget, sample_seen)) {
      const double value = 0.5 * trial->trial.number + 0.1;
      for (int step = 0; step < 3; ++step) storage->report(trial->id, step, value * step);
      storage->finish(trial->id, TrialState::kComplete, value);
    }
    return 0;
  } catch (const std::exception& error) {
    std::fprintf(stderr, "%s: %s\n", worker.c_str(), error.what());
    return 1;
  }
}

/// Each number 0..count-1 once, by trial.
void expect_numbers_once(const std::vector<StoredTrial>& trials, int count) {
  ASSERT_EQ(trials.size(), static_cast<std::size_t>(count));
  std::set<int> numbers;
  std::set<std::int64_t> ids;
  for (const auto& trial : trials) {
    numbers.insert(trial.trial.number);
    ids.insert(trial.id);
  }
  EXPECT_EQ(numbers.size(), static_cast<std::size_t>(count));
  EXPECT_EQ(ids.size(), static_cast<std::size_t>(count));
  EXPECT_EQ(*numbers.begin(), 0);
  EXPECT_EQ(*numbers.rbegin(), count - 1);
}

TEST_P(StudyStorage_Unit, FourProcessesShareOneStudyWithoutLosingOrRepeatingATrial) {
  const auto path = fresh("four_workers");
  // The children create the database and the study themselves, all at once:
  // each waits on the pipe until the parent closes it.
  int gate[2];
  ASSERT_EQ(pipe(gate), 0);
  std::vector<pid_t> children;
  for (int i = 0; i < 4; ++i) {
    children.push_back(spawn([&, i] {
      close(gate[1]);
      char byte = 0;
      if (read(gate[0], &byte, 1) != 0) return 2;
      return run_worker(path, "worker" + std::to_string(i));
    }));
  }
  close(gate[0]);
  close(gate[1]);
  for (const pid_t child : children) EXPECT_EQ(wait_for(child), 0);

  auto storage = open_storage(path);
  const auto trials =
      storage->trials(storage->open_study(kStudy, Direction::kMaximize, study_spec()));
  expect_numbers_once(trials, kBudget);
  for (const auto& trial : trials) {
    EXPECT_EQ(trial.trial.state, TrialState::kComplete) << trial.trial.number;
    EXPECT_EQ(trial.trial.value, 0.5 * trial.trial.number + 0.1);
    EXPECT_EQ(trial.trial.intermediate_values.size(), 3u);
    // Sampled under the lock: each trial saw exactly the ones before it.
    EXPECT_EQ(trial.trial.params.at("seen"), trial.trial.number);
  }
  EXPECT_EQ(raw(path, "SELECT COUNT(*) FROM studies"), "1");
  EXPECT_EQ(intact(path), true);
}

TEST_P(StudyStorage_Unit, AWorkerKilledMidTrialLosesNothingAndCountsNothingTwice) {
  const auto path = fresh("killed_worker");
  open_storage(path)->open_study(kStudy, Direction::kMaximize, study_spec());

  // The victim starts a trial, says so through the pipe, and waits to be killed.
  int started[2];
  ASSERT_EQ(pipe(started), 0);
  const pid_t victim = spawn([&] {
    close(started[0]);
    try {
      auto storage = open_storage(path);
      const int study = storage->open_study(kStudy, Direction::kMaximize, study_spec());
      const auto trial = storage->start_trial(study, "victim", kBudget, sample_seen);
      if (!trial) return 2;
      storage->report(trial->id, 0, 123.0);
      const char byte = 1;
      if (write(started[1], &byte, 1) != 1) return 3;
      for (;;) pause();
    } catch (const std::exception& error) {
      std::fprintf(stderr, "victim: %s\n", error.what());
      return 1;
    }
  });
  close(started[1]);
  char byte = 0;
  ASSERT_EQ(read(started[0], &byte, 1), 1);
  close(started[0]);

  // Three workers run while the victim is killed mid-trial.
  std::vector<pid_t> workers;
  for (int i = 0; i < 3; ++i) {
    workers.push_back(spawn([&, i] { return run_worker(path, "worker" + std::to_string(i)); }));
  }
  ASSERT_EQ(kill(victim, SIGKILL), 0);
  EXPECT_EQ(wait_for(victim), -SIGKILL);
  for (const pid_t worker : workers) EXPECT_EQ(wait_for(worker), 0);

  int study = 0;
  {
    auto storage = open_storage(path);
    study = storage->open_study(kStudy, Direction::kMaximize, study_spec());
    const auto trials = storage->trials(study);
    expect_numbers_once(trials, kBudget);  // the victim's RUNNING trial holds its place
    EXPECT_EQ(trials[0].trial.state, TrialState::kRunning);
    EXPECT_EQ(trials[0].worker, "victim");
    // Its heartbeat stops; the next worker fails it.
    std::this_thread::sleep_for(std::chrono::milliseconds(300));
    EXPECT_EQ(storage->fail_stale_trials(study, 0.25), std::vector<int>{0});
  }  // closed before the next fork

  std::vector<pid_t> finishers;
  for (int i = 0; i < 2; ++i) {
    finishers.push_back(spawn([&, i] { return run_worker(path, "finisher" + std::to_string(i)); }));
  }
  for (const pid_t finisher : finishers) EXPECT_EQ(wait_for(finisher), 0);

  const auto trials = open_storage(path)->trials(study);
  expect_numbers_once(trials, kBudget + 1);
  int complete = 0;
  for (const auto& trial : trials) complete += trial.trial.state == TrialState::kComplete;
  EXPECT_EQ(complete, kBudget);
  EXPECT_EQ(trials[0].trial.state, TrialState::kFail);
  EXPECT_EQ(trials[0].trial.intermediate_values.at(0), 123.0);
  const auto& retry = trials[kBudget];
  EXPECT_EQ(retry.retry_of, 0);
  EXPECT_EQ(retry.trial.state, TrialState::kComplete);
  EXPECT_EQ(retry.trial.params, trials[0].trial.params);
  EXPECT_EQ(raw(path, "SELECT COUNT(*) FROM retry_queue WHERE taken = 1"), "1");
  EXPECT_EQ(intact(path), true);
}

// --- PostgreSQL only.

TEST(PostgresStorage_Unit, VersionsItsSchemaAndRefusesOtherDatabases) {
  if (postgres_server().empty()) GTEST_SKIP() << "no PostgreSQL server (RL_TEST_POSTGRES)";
  const auto url = fresh_postgres("schema");
  open_storage(url)->open_study("s", Direction::kMaximize, study_spec());
  EXPECT_EQ(raw_postgres(url, "SELECT version FROM rl_schema"), "2");
  EXPECT_EQ(raw_postgres(url,
                         "SELECT string_agg(table_name, ',' ORDER BY table_name) FROM "
                         "information_schema.tables WHERE table_schema = current_schema()"),
            "intermediate_values,retry_queue,rl_schema,studies,trials");
  EXPECT_EQ(raw_postgres(url,
                         "SELECT data_type FROM information_schema.columns WHERE table_name = "
                         "'trials' AND column_name = 'value'"),
            "double precision");
  open_storage(url);  // an existing storage opens again

  raw_postgres(url, "UPDATE rl_schema SET version = 3");
  const auto newer = message_of<std::runtime_error>([&] { open_storage(url); });
  EXPECT_NE(newer.find("schema version 3 is newer"), std::string::npos) << newer;

  const auto foreign = fresh_postgres("foreign");
  raw_postgres(foreign, "CREATE TABLE studies(study_id INTEGER PRIMARY KEY, study_name TEXT)");
  const auto not_ours = message_of<std::runtime_error>([&] { open_storage(foreign); });
  EXPECT_NE(not_ours.find("not a study storage"), std::string::npos) << not_ours;

  const auto missing_db = postgres_server() + "/rl_no_such_database";
  const auto missing = message_of<std::runtime_error>([&] { open_storage(missing_db); });
  EXPECT_NE(missing.find("cannot connect"), std::string::npos) << missing;
  EXPECT_NE(missing.find("rl_no_such_database"), std::string::npos) << missing;
}

TEST(PostgresStorage_Unit, AWriterWaitsForAnotherWritersTransaction) {
  if (postgres_server().empty()) GTEST_SKIP() << "no PostgreSQL server (RL_TEST_POSTGRES)";
  const auto url = fresh_postgres("write_lock");
  auto storage = open_storage(url);
  const int study = storage->open_study("s", Direction::kMaximize, study_spec());
  // Another session holds the writers' lock for half a second; a trial can
  // start only after it lets go, and then sees the study as it left it.
  std::atomic<bool> held{false};
  std::atomic<bool> released{false};
  std::thread holder([&] {
    pqxx::connection connection(url);
    pqxx::work work(connection);
    work.exec("SELECT pg_advisory_xact_lock(" + std::to_string(0x726c5f7374756479LL) + ")");
    held = true;
    std::this_thread::sleep_for(std::chrono::milliseconds(500));
    released = true;  // just before the commit lets go of the lock
    work.commit();
  });
  while (!held) std::this_thread::sleep_for(std::chrono::milliseconds(1));
  const auto trial = storage->start_trial(study, "w", 5, sample_seen);
  EXPECT_TRUE(released) << "start_trial ran while another writer held the lock";
  holder.join();
  ASSERT_TRUE(trial);
  EXPECT_EQ(trial->trial.number, 0);
}

TEST(PostgresStorage_Unit, ALostConnectionIsOpenedAgainBetweenCalls) {
  if (postgres_server().empty()) GTEST_SKIP() << "no PostgreSQL server (RL_TEST_POSTGRES)";
  const auto url = fresh_postgres("reconnect");
  auto storage = open_storage(url);
  const int study = storage->open_study("s", Direction::kMaximize, study_spec());
  // The server ends every other session on the database, the storage's among them.
  EXPECT_EQ(raw_postgres(url,
                         "SELECT COUNT(pg_terminate_backend(pid)) FROM pg_stat_activity WHERE "
                         "datname = current_database() AND pid <> pg_backend_pid()"),
            "1");
  const auto trial = storage->start_trial(study, "w", 5, sample_seen);
  ASSERT_TRUE(trial) << "the next call reconnects";
  storage->finish(trial->id, TrialState::kComplete, 1.0);
  EXPECT_EQ(storage->trials(study).size(), 1u);
}

// --- URLs.

TEST(OpenStorage_Unit, ReadsSqliteUrlsAsSqlAlchemyDoes) {
  const fs::path absolute = fresh_db("absolute.db");
  ASSERT_TRUE(absolute.is_absolute());
  open_storage("sqlite:///" + absolute.string())  // four slashes in all
      ->open_study("s", Direction::kMaximize, study_spec());
  EXPECT_TRUE(fs::exists(absolute));

  const fs::path relative_target = fresh_db("relative.db");
  const auto relative = fs::relative(relative_target, fs::current_path());
  ASSERT_FALSE(relative.is_absolute());
  open_storage("sqlite:///" + relative.string());  // three slashes
  EXPECT_TRUE(fs::exists(relative_target));

  const fs::path plain = fresh_db("plain.db");
  open_storage(plain.string());
  EXPECT_TRUE(fs::exists(plain));
}

TEST(OpenStorage_Unit, OpensPostgresUrlsAndHidesTheirPasswords) {
  // Nothing listens on port 1: the connection is refused at once.
  for (const std::string url : {"postgresql://optuna:secret@127.0.0.1:1/studies",
                                "postgres://127.0.0.1:1/studies?password=secret&connect_timeout=5",
                                "postgresql+psycopg2://optuna:secret@127.0.0.1:1/studies"}) {
    const auto message = message_of<std::runtime_error>([&] { open_storage(url); });
    EXPECT_NE(message.find("PostgreSQL storage"), std::string::npos) << message;
    EXPECT_NE(message.find("cannot connect"), std::string::npos) << message;
    EXPECT_NE(message.find("127.0.0.1:1/studies"), std::string::npos) << message;
    EXPECT_EQ(message.find("secret"), std::string::npos) << message;
  }
}

TEST(OpenStorage_Unit, RefusesOtherSchemesAndSqliteUrlsWithoutAFile) {
  const auto mysql = message_of<std::invalid_argument>([] { open_storage("mysql://db/studies"); });
  EXPECT_NE(mysql.find("'mysql://db/studies'"), std::string::npos) << mysql;

  for (const std::string url :
       {"", "sqlite://", "sqlite:///", "sqlite:///:memory:", "sqlite://host/study.db",
        "sqlite:///study.db?timeout=5", "sqlite:study.db", "sqlite:/study.db"}) {
    const auto message = message_of<std::invalid_argument>([&] { open_storage(url); });
    if (!url.empty()) {
      EXPECT_NE(message.find(url), std::string::npos) << message;
    }
    EXPECT_NE(message.find("sqlite:////absolute/path.db"), std::string::npos) << message;
  }
}

}  // namespace
}  // namespace rl::study
