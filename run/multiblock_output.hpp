#pragma once
// Fields of a multi-block solution for ParaView: fields/<block>_<step>.vts per block (p,
// velocity, vorticity, Q as graph/output.hpp, plus iblank: 1 field, 0 hole, −1 receiver),
// fields/step_<step>.vtm grouping them, and fields/flow.pvd listing every .vtm written so far.
#include <filesystem>
#include <string>
#include <utility>
#include <vector>

#include "flow/block.hpp"

namespace flapsim::run {

class MultiBlockFields {
 public:
  // series: the .vtm files a restarted run's checkpoint lists (the series continues).
  explicit MultiBlockFields(std::filesystem::path dir, std::vector<std::pair<double, std::string>> series = {})
      : dir_(std::move(dir)), series_(std::move(series)) {}
  void write(const std::vector<flow::Block>& blocks, long step, double time);
  const std::vector<std::pair<double, std::string>>& series() const { return series_; }

 private:
  std::filesystem::path dir_;
  std::vector<std::pair<double, std::string>> series_;
};

}  // namespace flapsim::run
