#include "run/multiblock_output.hpp"

#include <cstdio>

#include "common/vtk.hpp"
#include "run/output.hpp"

namespace flapsim::run {

void MultiBlockFields::write(const std::vector<flow::Block>& blocks, long step, double time) {
  std::filesystem::create_directories(dir_);
  char tag[32];
  std::snprintf(tag, sizeof tag, "%06ld", step);
  std::vector<std::pair<std::string, std::string>> members;
  for (const flow::Block& b : blocks) {
    const auto& L = b.L;
    std::vector<double> x, y, z;
    VtkField ib{"iblank", 1, {}};
    for (int k = 0; k < L.nk; ++k)
      for (int j = 0; j < L.nj; ++j)
        for (int i = 0; i < L.ni; ++i) {
          long o = L.at(i, j, k);
          x.push_back(b.x[0][o]); y.push_back(b.x[1][o]); z.push_back(b.x[2][o]);
          ib.data.push_back(b.iblank.empty() ? 1.0 : double(b.iblank[std::size_t(o)]));
        }
    auto fields = flow_fields(b);
    fields.push_back(std::move(ib));
    const std::string name = b.name + "_" + tag + ".vts";
    write_vts(dir_ / name, {L.ni, L.nj, L.nk}, x, y, z, fields);
    members.emplace_back(b.name, name);
  }
  const std::string vtm = std::string("step_") + tag + ".vtm";
  write_vtm(dir_ / vtm, members);
  series_.emplace_back(time, vtm);
  write_pvd(dir_ / "flow.pvd", series_);
}

}  // namespace flapsim::run
