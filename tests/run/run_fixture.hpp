#pragma once
// What the run/ tests share: output folders under the build tree, byte comparison of two runs'
// files, and the small overset system (a cylinder O-grid in a Cartesian box) several of them run.
#include <cstring>
#include <filesystem>
#include <string>

#include "common/files.hpp"
#include "run/flow_run.hpp"

namespace flapsim::tests {

// FLAPSIM_BINARY_DIR/test-out/<name>, emptied.
inline std::filesystem::path out_dir(const std::string& name) {
  std::filesystem::path p = std::filesystem::path(FLAPSIM_BINARY_DIR) / "test-out" / name;
  std::filesystem::remove_all(p);
  return p;
}

// A quiet run into out_dir(name).
inline run::RunSetup test_run(const std::string& name, int threads) {
  run::RunSetup r;
  r.out = out_dir(name);
  r.threads = threads;
  r.quiet = true;
  return r;
}

// The same setup, restarting from the run's own output.
inline run::RunSetup restart_of(const run::RunSetup& a) {
  run::RunSetup r = a;
  r.restart = a.out.string();
  return r;
}

inline bool same_bytes(const std::filesystem::path& a, const std::filesystem::path& b) {
  const std::string x = read_file(a), y = read_file(b);
  return x.size() == y.size() && std::memcmp(x.data(), y.data(), x.size()) == 0;
}

// A cylinder O-grid (33×13×3, r = 0.5 … 1.5, extruded 0.2 with symmetry ends) in a
// background_ni×25×3 Cartesian box of side 6 with far-field sides, Re 20, uniform stream, loads
// on the span's area; `cylinder` adds keys to the cylinder's block (e.g. its motion). The caller
// appends [time], [solver] and [output].
inline std::string cylinder_in_box(const std::string& name, int background_ni = 25, const std::string& cylinder = "") {
  return "[case]\nname = \"" + name + "\"\n" + R"([[block]]
name = "background"
type = "box"
points = [)" + std::to_string(background_ni) + R"(, 25, 3]
lo = [-3.0, -3.0, 0.0]
hi = [3.0, 3.0, 0.2]
bc = { i_lo = "farfield", i_hi = "farfield", j_lo = "farfield", j_hi = "farfield", k_lo = "symmetry", k_hi = "symmetry" }
[[block]]
name = "cyl"
type = "cylinder"
points = [33, 13, 3]
radius = 0.5
outer_radius = 1.5
z_hi = 0.2
)" + cylinder + R"([overset]
hole_margin = 0.05
[flow]
re = 20.0
[freestream]
velocity = [1.0, 0.0, 0.0]
[initial]
velocity = [1.0, 0.0, 0.0]
[loads]
area = 0.2
)";
}

}  // namespace flapsim::tests
