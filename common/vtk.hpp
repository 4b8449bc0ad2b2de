#pragma once
// VTK XML writers for ParaView: .vts (one structured block, raw appended binary),
// .vtm (multiblock of .vts files), .pvd (time series of .vtm/.vts files).
#include <array>
#include <filesystem>
#include <string>
#include <utility>
#include <vector>

namespace flapsim {

// A field on the points (or cells) of an ni×nj×nk block, i fastest. ncomp = 1 (scalar) or 3
// (vector). Written as Float64, or as UInt8 (values 0..255: VTK's vtkGhostType array).
struct VtkField {
  std::string name;
  int ncomp = 1;
  std::vector<double> data;   // ni*nj*nk*ncomp values ((ni−1)(nj−1)(nk−1)·ncomp on cells), interleaved
  bool uint8 = false;
};

// Points as separate x, y, z arrays (i fastest, no ghosts). Writes atomically.
void write_vts(const std::filesystem::path& path, std::array<int, 3> dims,
               const std::vector<double>& x, const std::vector<double>& y,
               const std::vector<double>& z, const std::vector<VtkField>& fields,
               const std::vector<VtkField>& cell_fields = {});

// blocks: (name, path relative to the .vtm's folder)
void write_vtm(const std::filesystem::path& path,
               const std::vector<std::pair<std::string, std::string>>& blocks);

// steps: (time, path relative to the .pvd's folder)
void write_pvd(const std::filesystem::path& path,
               const std::vector<std::pair<double, std::string>>& steps);

}  // namespace flapsim
