#pragma once
// Outputs of a run: the fields of a block (p, velocity, vorticity, Q), line probes, checkpoints.
#include <array>
#include <filesystem>
#include <functional>
#include <span>
#include <string>
#include <vector>

#include "common/case.hpp"
#include "common/rigid.hpp"
#include "common/json.hpp"
#include "common/vtk.hpp"
#include "flow/block.hpp"
#include "graph/connectivity.hpp"

namespace flapsim::run {

// p, velocity, vorticity ω = ∇×u and Q = ½(|Ω|² − |S|²) at the nodes; gradients by
// ∂/∂x_j = J Σ_l S^l_j ∂/∂ξ^l, central inside, one-sided at non-periodic block faces.
std::vector<VtkField> flow_fields(const flow::Block& b);

struct ProbeSample {
  std::array<double, 3> x;
  double q[4];
  bool found;
};

// A line probe: `points` samples from `from` to `to` (earth frame, c).
struct LineProbe {
  std::string name;
  std::array<double, 3> from{0, 0, 0}, to{1, 0, 0};
  int points = 101;
};
// The [[probe]] tables of a case (docs/cases.md).
// Probe names are unique; a line has 2 .. kMaxProbePoints points (docs/cases.md).
inline constexpr long kMaxProbePoints = 1L << 20;
std::vector<LineProbe> read_probes(const Section& root);
// Samples each probe with `sample`, writes out/probes/<name>.csv and puts the extrema along
// it into results["probes"][name] ({p,u,v,w}_{min,max}: scalar results a grid study can
// follow, e.g. the cavity's u_min). Returns the file names for summary.json's outputs.
using LineSampler = std::function<std::vector<ProbeSample>(const LineProbe&)>;
Json write_probes(const std::filesystem::path& out, const std::vector<LineProbe>& probes, const LineSampler& sample, Json& results);

// A case parameter that defines the discrete problem a checkpoint holds a solution of
// (docs/cases.md, "Checkpoints"): a restart must have the same values, bit for bit. `name` is
// the case key (or what it is, e.g. "grid of block 'cyl'"), `value` one or more numbers.
struct ProblemParam {
  std::string name;
  std::vector<double> value;
};
using ProblemParams = std::vector<ProblemParam>;
// FNV-1a of a block's block-frame node coordinates, as a double (the top 53 bits: exact): two
// grids of the same dims but another spacing or shape differ in it.
double grid_signature(const flow::Block& b);
// FNV-1a of a motion law's state (position, velocity, acceleration, attitude, rates) at
// `samples` times k·period/samples, as grid_signature: laws that differ where sampled differ in it.
double motion_signature(const std::function<RigidMotion(double)>& law, double period, int samples = 64);
// InputError naming `file` and the first parameter of `run` whose value differs from the
// checkpoint's (every difference listed), or one the checkpoint lacks or has over.
void check_problem(const std::filesystem::path& file, const ProblemParams& checkpoint, const ProblemParams& run);

// Checkpoint of a run, single- or multi-block: checkpoint/<name>.bin, one file written
// atomically (a kill mid-write leaves the previous checkpoint whole), plus checkpoint.json
// saying what it holds. Per block it keeps the node values of q and qn: at the end of step n
// they are qⁿ and qⁿ⁻¹, the two levels the next BDF2 step reads (the step shifts
// qnm1 ← qn before anything reads qnm1, so qⁿ⁻² is not needed); ghosts follow from the nodes.
// Format 3 (FLAPCKP3, docs/cases.md) adds to format 2 the problem parameters, the driver's
// counts, the running sums per observer and an FNV-1a checksum of every byte before it.
struct CheckpointMeta {
  int format = 3;                 // 1, 2 (read only), 3
  std::string case_name;
  ProblemParams problem;          // format 3
  long step = 0;                  // physical time level n
  double time = 0, dt_prev = 0;
  long iterations = 0;            // steady: iterations done
  double res0 = 0;                // steady: reference residual of the relative tolerance
  // The driver's counts over the whole run (unsteady); -1: not carried (formats 1 and 2).
  long pseudo_iterations = -1, steps_not_converged = -1;
  // The observers' running sums (time-mean loads and weight), one list per observer in
  // observer order; format 2 holds them as one flat list (sums[0]).
  std::vector<std::vector<double>> sums;
  std::vector<std::pair<double, std::string>> fields;   // field series written so far (time, file)
};
struct Checkpoint {
  CheckpointMeta meta;
  struct BlockState {
    std::string name;
    std::array<int, 3> dims{};
    std::vector<double> values;   // q then qn, 4 variables each, nodes i fastest
  };
  std::vector<BlockState> blocks;
};

// Bounds a checkpoint's counts are read with (beyond them it is damaged, not a long run).
inline constexpr long kMaxCheckpointSteps = 1L << 31;

// Where --restart DIR points: DIR/checkpoint if it exists (a run's out folder), else DIR.
std::filesystem::path checkpoint_dir_of(const std::string& restart);
std::filesystem::path checkpoint_file(const std::filesystem::path& dir, const std::string& name);   // dir/<name>.bin
void write_checkpoint(const std::filesystem::path& dir, const std::string& name, std::span<const flow::Block> blocks,
                      const CheckpointMeta& m);
// Reads dir/<name>.bin (also the formats before: FLAPCKP1, single-block; FLAPCKP2, no problem
// parameters, counts or checksum) and checks it against the case and its blocks: InputError
// naming the file and what differs (checksum, case, block count, block name, dims, truncated or
// foreign file, a count out of range, a reference residual that is not positive, a value of the
// state or the sums that is not finite). The problem parameters are the caller's to check.
Checkpoint read_checkpoint(const std::filesystem::path& dir, const std::string& name, const std::string& case_name,
                           std::span<const flow::Block> blocks);
// Copies the checkpoint's q and qn into the blocks (node values; ghosts filled from them).
// Call after the blocks were moved to the checkpoint's time and the connectivity rebuilt.
void restore_fields(const Checkpoint& ck, std::span<flow::Block> blocks);
// A restarted run's history continues after the checkpoint: rows whose first column (step,
// iteration or time) is past `last` (written after the checkpoint by the run that stopped) are
// dropped. `last` is compared as the rows print it (10 digits: exact for step counts).
void trim_history(const std::filesystem::path& path, double last);

}  // namespace flapsim::run
