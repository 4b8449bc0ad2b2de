#pragma once
// The field output of every run, single- or multi-block, for ParaView and VTK's readers:
//   fields/<block>_<n>.vts   per block: p, velocity, vorticity, Q (flow_fields), iblank and
//                            vtkGhostType on the points
//   fields/step_<n>.vtm      the blocks of iteration or step n
//   fields/flow.pvd          every .vtm written so far, with its time
// A periodic direction is written with its duplicate seam plane (the first plane again,
// shifted by the period), so an O-grid closes: no wedge is missing from a slice or surface.
// iblank: 0 hole, 1 field, 2 receiver (a threshold iblank >= 1 keeps the solution, field and
// interpolated nodes, and drops only the holes). Holes also get vtkGhostType = HIDDENPOINT
// (2, vtkDataSetAttributes), so ParaView blanks the cells touching them without a filter.
#include <filesystem>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "flow/block.hpp"

namespace flapsim::run {

inline constexpr double iblank_hole = 0, iblank_field = 1, iblank_receiver = 2;   // as written
inline constexpr unsigned char vtk_hidden_point = 2;   // vtkDataSetAttributes::HIDDENPOINT

// One block's .vts (with its seam planes, iblank and vtkGhostType).
void write_block_vts(const std::filesystem::path& path, const flow::Block& b);

class FieldSeries {
 public:
  // series: the .vtm files a restarted run's checkpoint lists (the series continues).
  explicit FieldSeries(std::filesystem::path dir, std::vector<std::pair<double, std::string>> series = {})
      : dir_(std::move(dir)), series_(std::move(series)) {}
  void write(std::span<const flow::Block> blocks, long index, double time);
  const std::vector<std::pair<double, std::string>>& series() const { return series_; }

 private:
  std::filesystem::path dir_;
  std::vector<std::pair<double, std::string>> series_;
};

}  // namespace flapsim::run
