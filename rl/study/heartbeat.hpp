#pragma once
// A RUNNING trial's sign of life while its worker trains: a thread of its own,
// with its own storage connection, refreshes the trial's heartbeat every
// `interval` seconds, so other workers never fail the trial as stale
// (Optuna's heartbeat thread). The thread never takes its worker down: a beat
// that fails (a database busy past its timeout, a lost connection) is tried
// again at the next one, and a trial the storage no longer runs (another
// worker failed it as stale, e.g. after this machine slept) ends the beats and
// is reported by lost(), so the worker drops the trial's result.
//
//   {
//     Heartbeat heartbeat(url, trial->id, stale_after_seconds / 4);
//     train();
//     if (heartbeat.lost()) ...   // the trial's retry runs elsewhere
//   }   // the beats stop here

#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <mutex>
#include <string>
#include <thread>

namespace rl::study {

class Heartbeat {
 public:
  /// Starts beating for trial `trial_id` of the storage at `url` (as
  /// open_storage takes it), the first beat `interval_seconds` from now.
  /// Throws std::invalid_argument for an interval that is not positive.
  Heartbeat(std::string url, std::int64_t trial_id, double interval_seconds);
  /// Stops the beats, waiting at most for the one under way.
  ~Heartbeat();
  Heartbeat(const Heartbeat&) = delete;
  Heartbeat& operator=(const Heartbeat&) = delete;

  /// The storage said the trial is no longer RUNNING: the beats have stopped.
  bool lost() const { return lost_; }
  /// How many beats reached the storage.
  int beats() const { return beats_; }
  /// The last failed beat's message ("" if none failed).
  std::string last_error() const;

 private:
  void beat_until_stopped(const std::string& url, std::int64_t trial_id, double interval_seconds);

  mutable std::mutex mutex_;
  std::condition_variable stop_;
  bool stopped_ = false;
  std::string last_error_;
  std::atomic<bool> lost_{false};
  std::atomic<int> beats_{0};
  std::thread thread_;  // last: it starts once the members it uses exist
};

}  // namespace rl::study
