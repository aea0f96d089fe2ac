#include "rl/study/heartbeat.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <memory>
#include <stdexcept>

#include "rl/study/storage.hpp"

namespace rl::study {

Heartbeat::Heartbeat(std::string url, std::int64_t trial_id, double interval_seconds) {
  if (!(interval_seconds > 0) || !std::isfinite(interval_seconds)) {
    throw std::invalid_argument("heartbeat interval must be a positive number of seconds, not " +
                                std::to_string(interval_seconds));
  }
  thread_ = std::thread([this, url = std::move(url), trial_id, interval_seconds] {
    beat_until_stopped(url, trial_id, interval_seconds);
  });
}

Heartbeat::~Heartbeat() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stopped_ = true;
  }
  stop_.notify_all();
  thread_.join();
}

std::string Heartbeat::last_error() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return last_error_;
}

void Heartbeat::beat_until_stopped(const std::string& url, std::int64_t trial_id,
                                   double interval_seconds) {
  // At most a day: a longer wait would overflow the clock's nanoseconds.
  const auto period = std::chrono::duration<double>(std::min(interval_seconds, 86'400.0));
  std::unique_ptr<StudyStorage> storage;
  std::unique_lock<std::mutex> lock(mutex_);
  while (!stop_.wait_for(lock, period, [&] { return stopped_; })) {
    // The storage is called unlocked: a stop need not wait for a slow beat's
    // lock, only for its end.
    lock.unlock();
    std::string error;
    try {
      if (!storage) storage = open_storage(url);
      storage->heartbeat(trial_id);
      ++beats_;
    } catch (const TrialNotRunning&) {
      lost_ = true;
    } catch (const std::exception& failed) {
      error = failed.what();  // tried again at the next beat (PostgreSQL reconnects)
    } catch (...) {
      error = "an unknown exception";
    }
    lock.lock();
    if (!error.empty()) last_error_ = error;
    if (lost_) return;
  }
}

}  // namespace rl::study
