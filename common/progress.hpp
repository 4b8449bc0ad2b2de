#pragma once
// Progress on stderr for long runs (rate-limited), and Ctrl-C as a request to stop cleanly:
// the first SIGINT sets a flag the drivers poll (they checkpoint and exit), a second one
// terminates at once.
#include <chrono>
#include <string>

namespace flapsim {

// A number for progress lines and tables, printf-formatted (default: 3 significant digits, e).
std::string format_number(double v, const char* printf_format = "%.3e");

void install_interrupt_handler();
bool interrupt_requested();
void clear_interrupt();              // tests

class Progress {
 public:
  explicit Progress(std::string label, double min_interval_s = 1.0);
  // done/total in any unit (steps, iterations); `extra` is appended (e.g. residual).
  void update(double done, double total, const std::string& extra, bool force = false);
  void finish(const std::string& extra);
  double elapsed() const;
  // A resumed run: `done` units are already behind it, so the rate and ETA count from there
  // (and from now), not from zero.
  void count_from(double done);
 private:
  std::string label_;
  double min_interval_;
  std::chrono::steady_clock::time_point start_, last_;
  double done0_ = 0;
  bool printed_ = false;
};

}  // namespace flapsim
