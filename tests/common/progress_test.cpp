// Progress lines of a resumed run: the rate and ETA count the work of this process only.
#include <gtest/gtest.h>

#include <chrono>
#include <cstdio>
#include <string>
#include <thread>

#include "common/progress.hpp"

namespace {

// The "R/s" figure of the last progress line printed to stderr.
double printed_rate(const std::string& err) {
  const auto line = err.rfind('[');
  double done = 0, total = 0, rate = 0;
  char extra[64] = {0};
  EXPECT_EQ(std::sscanf(err.c_str() + line, "[%*[^]]] %lf/%lf  %63s  %lf/s", &done, &total, extra, &rate), 4) << err;
  return rate;
}

}  // namespace

TEST(Progress, AResumedRunsRateCountsOnlyTheStepsItTook) {
  flapsim::Progress p("disturbance", 0.0);
  p.count_from(200);   // restored from a checkpoint at step 200
  std::this_thread::sleep_for(std::chrono::milliseconds(200));
  testing::internal::CaptureStderr();
  p.update(202, 1500, "x", true);   // two steps in ≈ 0.2 s: ≈ 10 per second, not 1 010
  const double rate = printed_rate(testing::internal::GetCapturedStderr());
  EXPECT_GT(rate, 0.0);    // a loaded host only sleeps longer: no lower bound beyond this
  EXPECT_LT(rate, 10.5);   // 2 steps / (≥ 0.2 s); counting from step 0 it would print ≈ 1 010
}
