// The loop closer's worker: results in the order submitted whatever the work's timing, an exception carried back
// to the caller, and the count of jobs not finished.
#include "serial_worker.h"

#include <chrono>
#include <mutex>
#include <stdexcept>
#include <thread>

#include <gtest/gtest.h>

namespace strata::detail {

TEST(SerialWorker, ReturnsResultsInTheOrderSubmitted) {
  // Early jobs take longest: a worker that let them finish out of order would show it.
  SerialWorker<int, int> worker([](int& x) {
    std::this_thread::sleep_for(std::chrono::milliseconds(x < 3 ? 20 : 0));
    return x * x;
  });
  for (int i = 0; i < 8; ++i) worker.submit(i);
  for (int i = 0; i < 8; ++i) EXPECT_EQ(worker.take(), i * i);
  EXPECT_EQ(worker.unfinished(), 0u);
}

TEST(SerialWorker, CountsTheJobsNotFinished) {
  std::mutex gate;
  std::unique_lock<std::mutex> hold(gate);  // the work waits until the test lets it go
  SerialWorker<int, int> worker([&](int& x) {
    std::lock_guard<std::mutex> pass(gate);
    return x;
  });
  worker.submit(1);
  worker.submit(2);
  EXPECT_EQ(worker.unfinished(), 2u);
  hold.unlock();
  EXPECT_EQ(worker.take(), 1);
  EXPECT_EQ(worker.take(), 2);
  EXPECT_EQ(worker.unfinished(), 0u);
}

TEST(SerialWorker, CarriesAnExceptionBackToTake) {
  SerialWorker<int, int> worker([](int& x) {
    if (x == 1) throw std::runtime_error("job 1 failed");
    return x;
  });
  worker.submit(0);
  worker.submit(1);
  worker.submit(2);
  EXPECT_EQ(worker.take(), 0);
  EXPECT_THROW(worker.take(), std::runtime_error);
  EXPECT_EQ(worker.take(), 2);  // the worker goes on
}

TEST(SerialWorker, StopsWithJobsQueued) {
  SerialWorker<int, int> worker([](int& x) {
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
    return x;
  });
  for (int i = 0; i < 100; ++i) worker.submit(i);
  // The destructor returns after the job in progress, without running the rest.
}

}  // namespace strata::detail
