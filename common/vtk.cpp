#include "common/vtk.hpp"

#include <algorithm>
#include <cstdint>
#include <sstream>
#include <stdexcept>

#include "common/files.hpp"

namespace flapsim {

void write_vts(const std::filesystem::path& path, std::array<int, 3> d, const std::vector<double>& x,
               const std::vector<double>& y, const std::vector<double>& z,
               const std::vector<VtkField>& fields, const std::vector<VtkField>& cell_fields) {
  const std::size_t np = std::size_t(d[0]) * d[1] * d[2];
  const std::size_t nc = std::size_t(std::max(1, d[0] - 1)) * std::max(1, d[1] - 1) * std::max(1, d[2] - 1);
  if (x.size() != np || y.size() != np || z.size() != np)
    throw std::runtime_error("write_vts: coordinate arrays do not match dims");
  std::ostringstream h;
  std::uint64_t offset = 0;
  const std::string extent = "0 " + std::to_string(d[0] - 1) + " 0 " + std::to_string(d[1] - 1) +
                             " 0 " + std::to_string(d[2] - 1);
  h << "<?xml version=\"1.0\"?>\n"
    << "<VTKFile type=\"StructuredGrid\" version=\"1.0\" byte_order=\"LittleEndian\" header_type=\"UInt64\">\n"
    << "<StructuredGrid WholeExtent=\"" << extent << "\">\n<Piece Extent=\"" << extent << "\">\n";
  auto arrays = [&](const char* tag, const std::vector<VtkField>& fs, std::size_t n) {
    h << "<" << tag << ">\n";
    for (const auto& f : fs) {
      if (f.data.size() != n * std::size_t(f.ncomp))
        throw std::runtime_error("write_vts: field " + f.name + " has the wrong size");
      h << "<DataArray type=\"" << (f.uint8 ? "UInt8" : "Float64") << "\" Name=\"" << f.name << "\" NumberOfComponents=\"" << f.ncomp
        << "\" format=\"appended\" offset=\"" << offset << "\"/>\n";
      offset += 8 + f.data.size() * (f.uint8 ? 1 : 8);
    }
    h << "</" << tag << ">\n";
  };
  arrays("PointData", fields, np);
  arrays("CellData", cell_fields, nc);
  h << "<Points>\n<DataArray type=\"Float64\" NumberOfComponents=\"3\" format=\"appended\" offset=\""
    << offset << "\"/>\n</Points>\n</Piece>\n</StructuredGrid>\n<AppendedData encoding=\"raw\">\n_";
  AtomicFile out(path);
  const std::string head = h.str();
  out.write(head.data(), head.size());
  for (const auto* fs : {&fields, &cell_fields})
    for (const auto& f : *fs) {
      if (f.uint8) {
        std::vector<std::uint8_t> b(f.data.begin(), f.data.end());
        out.write_pod(std::uint64_t(b.size()));
        out.write(b.data(), b.size());
      } else {
        std::uint64_t n = f.data.size() * 8;
        out.write_pod(n);
        out.write(f.data.data(), n);
      }
    }
  std::vector<double> pts(3 * np);
  for (std::size_t i = 0; i < np; ++i) { pts[3 * i] = x[i]; pts[3 * i + 1] = y[i]; pts[3 * i + 2] = z[i]; }
  std::uint64_t n = pts.size() * 8;
  out.write_pod(n);
  out.write(pts.data(), n);
  const std::string tail = "\n</AppendedData>\n</VTKFile>\n";
  out.write(tail.data(), tail.size());
  out.commit();
}

void write_vtm(const std::filesystem::path& path,
               const std::vector<std::pair<std::string, std::string>>& blocks) {
  std::ostringstream o;
  o << "<?xml version=\"1.0\"?>\n<VTKFile type=\"vtkMultiBlockDataSet\" version=\"1.0\">\n<vtkMultiBlockDataSet>\n";
  for (std::size_t i = 0; i < blocks.size(); ++i)
    o << "<DataSet index=\"" << i << "\" name=\"" << blocks[i].first << "\" file=\"" << blocks[i].second << "\"/>\n";
  o << "</vtkMultiBlockDataSet>\n</VTKFile>\n";
  atomic_write(path, o.str());
}

void write_pvd(const std::filesystem::path& path, const std::vector<std::pair<double, std::string>>& steps) {
  std::ostringstream o;
  o.precision(12);
  o << "<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"1.0\">\n<Collection>\n";
  for (const auto& [t, f] : steps) o << "<DataSet timestep=\"" << t << "\" file=\"" << f << "\"/>\n";
  o << "</Collection>\n</VTKFile>\n";
  atomic_write(path, o.str());
}

}  // namespace flapsim
