#pragma once
// Error types with the exit codes of the command-line contract (docs/conventions.md):
//   InputError -> exit 2 (bad input: names the file, the key or cell, what was expected)
//   RunError   -> exit 1 (the run failed: diverged, did not converge; says where)
#include <stdexcept>
#include <string>

namespace flapsim {

struct InputError : std::runtime_error {
  std::string file, key, expected;
  InputError(std::string file_, std::string key_, std::string expected_, std::string got = "")
      : std::runtime_error(compose(file_, key_, expected_, got)),
        file(std::move(file_)), key(std::move(key_)), expected(std::move(expected_)) {}
  static std::string compose(const std::string& f, const std::string& k, const std::string& e,
                             const std::string& g) {
    std::string m = f.empty() ? std::string("input") : f;
    if (!k.empty()) m += ": key '" + k + "'";
    m += ": expected " + e;
    if (!g.empty()) m += ", got " + g;
    return m;
  }
};

struct RunError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// A solution that blew up (non-finite or runaway residual): the message names block, cell and
// variable. Drivers report it as results.status = "diverged" and keep their last checkpoint.
struct DivergedError : RunError {
  using RunError::RunError;
};

}  // namespace flapsim
