// SerialWorker (internal): one function run over a sequence of jobs, in the order submitted, on a thread of its
// own; the results come back in that order. A caller hands off slow work and takes each result at a point it fixes
// itself (the loop closer: keyframe k's loop at keyframe k + delay), so what it gets never depends on how the two
// threads are timed, only how long it waits does.
#pragma once

#include <condition_variable>
#include <cstddef>
#include <deque>
#include <exception>
#include <functional>
#include <mutex>
#include <thread>
#include <utility>

namespace strata::detail {

template <class Job, class Result>
class SerialWorker {
 public:
  explicit SerialWorker(std::function<Result(Job&)> work) : work_(std::move(work)), thread_([this] { run(); }) {}
  // Stops after the job in progress; jobs not started are dropped.
  ~SerialWorker() {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      stopping_ = true;
    }
    changed_.notify_all();
    thread_.join();
  }
  SerialWorker(const SerialWorker&) = delete;
  SerialWorker& operator=(const SerialWorker&) = delete;

  void submit(Job job) {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      jobs_.push_back(std::move(job));
      ++unfinished_;
    }
    changed_.notify_all();
  }

  // The oldest result not yet taken, waiting for it; an exception the work threw is thrown here. Only after a
  // submit() that has not been taken yet.
  Result take() {
    std::unique_lock<std::mutex> lock(mutex_);
    changed_.wait(lock, [this] { return !results_.empty(); });
    Outcome r = std::move(results_.front());
    results_.pop_front();
    if (r.first) std::rethrow_exception(r.first);
    return std::move(r.second);
  }

  // Jobs submitted and not finished yet (queued or in progress).
  std::size_t unfinished() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return unfinished_;
  }

 private:
  using Outcome = std::pair<std::exception_ptr, Result>;

  void run() {
    for (;;) {
      Job job;
      {
        std::unique_lock<std::mutex> lock(mutex_);
        changed_.wait(lock, [this] { return stopping_ || !jobs_.empty(); });
        if (stopping_) return;
        job = std::move(jobs_.front());
        jobs_.pop_front();
      }
      Outcome outcome;
      try {
        outcome.second = work_(job);
      } catch (...) {
        outcome.first = std::current_exception();
      }
      {
        std::lock_guard<std::mutex> lock(mutex_);
        results_.push_back(std::move(outcome));
        --unfinished_;
      }
      changed_.notify_all();
    }
  }

  std::function<Result(Job&)> work_;
  mutable std::mutex mutex_;
  std::condition_variable changed_;
  std::deque<Job> jobs_;
  std::deque<Outcome> results_;
  std::size_t unfinished_ = 0;
  bool stopping_ = false;
  std::thread thread_;  // last: it starts once everything above is in place
};

}  // namespace strata::detail
