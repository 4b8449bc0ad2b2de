#include "run/fields.hpp"

#include <cstdio>

#include "common/vtk.hpp"
#include "graph/connectivity.hpp"
#include "run/output.hpp"

namespace flapsim::run {

void write_block_vts(const std::filesystem::path& path, const flow::Block& b) {
  const auto& L = b.L;
  const int n[3] = {L.ni, L.nj, L.nk};
  std::array<int, 3> out{};
  for (int d = 0; d < 3; ++d) out[std::size_t(d)] = n[d] + (b.periodic(d) && n[d] > 1 ? 1 : 0);
  // Earth-frame period of each direction: x(duplicate plane) = x(first plane) + R·period.
  double shift[3][3] = {{0}};
  for (int d = 0; d < 3; ++d)
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c) shift[d][r] += b.motion.R[std::size_t(r)][std::size_t(c)] * b.period[std::size_t(d)][std::size_t(c)];

  const std::vector<VtkField> node = flow_fields(b);   // on the block's nodes, i fastest
  std::vector<VtkField> f;
  for (const VtkField& v : node) f.push_back({v.name, v.ncomp, {}, false});
  VtkField ib{"iblank", 1, {}, false}, ghost{"vtkGhostType", 1, {}, true};
  std::vector<double> x, y, z;
  for (int k = 0; k < out[2]; ++k)
    for (int j = 0; j < out[1]; ++j)
      for (int i = 0; i < out[0]; ++i) {
        const int idx[3] = {i, j, k};
        double p[3] = {0, 0, 0};
        int src[3];
        for (int d = 0; d < 3; ++d) {
          src[d] = idx[d] % n[d];
          if (idx[d] == n[d])
            for (int r = 0; r < 3; ++r) p[r] += shift[d][r];
        }
        const long o = L.at(src[0], src[1], src[2]);
        x.push_back(b.x[0][o] + p[0]); y.push_back(b.x[1][o] + p[1]); z.push_back(b.x[2][o] + p[2]);
        const std::size_t m = std::size_t(src[0]) + std::size_t(n[0]) * (std::size_t(src[1]) + std::size_t(n[1]) * std::size_t(src[2]));
        for (std::size_t a = 0; a < node.size(); ++a)
          for (int c = 0; c < node[a].ncomp; ++c) f[a].data.push_back(node[a].data[m * std::size_t(node[a].ncomp) + std::size_t(c)]);
        const signed char s = b.iblank.empty() ? graph::ib_field : b.iblank[std::size_t(o)];
        ib.data.push_back(s == graph::ib_hole ? iblank_hole : s == graph::ib_receiver ? iblank_receiver : iblank_field);
        ghost.data.push_back(s == graph::ib_hole ? vtk_hidden_point : 0);
      }
  f.push_back(std::move(ib));
  f.push_back(std::move(ghost));
  write_vts(path, out, x, y, z, f);
}

void FieldSeries::write(std::span<const flow::Block> blocks, long index, double time) {
  std::filesystem::create_directories(dir_);
  char tag[32];
  std::snprintf(tag, sizeof tag, "%06ld", index);
  std::vector<std::pair<std::string, std::string>> members;
  for (const flow::Block& b : blocks) {
    const std::string name = b.name + "_" + tag + ".vts";
    write_block_vts(dir_ / name, b);
    members.emplace_back(b.name, name);
  }
  const std::string vtm = std::string("step_") + tag + ".vtm";
  write_vtm(dir_ / vtm, members);
  series_.emplace_back(time, vtm);
  write_pvd(dir_ / "flow.pvd", series_);
}

}  // namespace flapsim::run
