#include "common/progress.hpp"

#include <atomic>
#include <csignal>
#include <cstdio>
#include <unistd.h>

namespace flapsim {

std::string format_number(double v, const char* printf_format) {
  char b[48];
  std::snprintf(b, sizeof b, printf_format, v);
  return b;
}

static std::atomic<int> g_interrupts{0};

extern "C" void flapsim_on_sigint(int) {
  if (g_interrupts.fetch_add(1) >= 1) {
    const char msg[] = "\nflapsim: second interrupt, stopping without checkpoint\n";
    ssize_t r = ::write(2, msg, sizeof msg - 1);
    (void)r;
    std::_Exit(130);
  }
}

// SIGTERM is what a batch scheduler sends before it kills a job: checkpoint as on Ctrl-C.
void install_interrupt_handler() {
  std::signal(SIGINT, flapsim_on_sigint);
  std::signal(SIGTERM, flapsim_on_sigint);
}
bool interrupt_requested() { return g_interrupts.load(std::memory_order_relaxed) > 0; }
void clear_interrupt() { g_interrupts = 0; }

Progress::Progress(std::string label, double min_interval_s)
    : label_(std::move(label)), min_interval_(min_interval_s),
      start_(std::chrono::steady_clock::now()), last_(start_) {}

double Progress::elapsed() const {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
}

void Progress::update(double done, double total, const std::string& extra, bool force) {
  auto now = std::chrono::steady_clock::now();
  if (!force && std::chrono::duration<double>(now - last_).count() < min_interval_) return;
  last_ = now;
  double el = elapsed();
  double rate = el > 0 ? (done - done0_) / el : 0;
  double eta = (rate > 0 && total > done) ? (total - done) / rate : 0;
  std::fprintf(stderr, "[%s] %.0f/%.0f  %s  %.2f/s  elapsed %.1fs  ETA %.0fs\n", label_.c_str(), done,
               total, extra.c_str(), rate, el, eta);
  printed_ = true;
}

void Progress::count_from(double done) {
  done0_ = done;
  start_ = last_ = std::chrono::steady_clock::now();
}

void Progress::finish(const std::string& extra) {
  std::fprintf(stderr, "[%s] done in %.2fs  %s\n", label_.c_str(), elapsed(), extra.c_str());
}

}  // namespace flapsim
