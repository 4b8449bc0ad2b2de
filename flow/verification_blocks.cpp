#include "flow/verification_blocks.hpp"

namespace flapsim::flow {

namespace {
// An O-grid's faces: periodic azimuth, wall or Dirichlet at j = 0, the overset face outside.
std::array<FaceBc, 6> ogrid_faces(bool wall, Bc ends) {
  std::array<FaceBc, 6> bc;
  bc[0].type = bc[1].type = bc_kind("periodic");
  bc[2].type = wall ? bc_kind("wall") : bc_kind("dirichlet");
  bc[3].type = bc_kind("dirichlet");   // overset face: receivers
  bc[4].type = bc[5].type = ends;
  return bc;
}
}  // namespace

Block cylinder_block(int ni, int nj, int nk, double r0, double r1, double z0, double z1, bool wall, double ratio,
                     const std::string& file) {
  return make_block(meshgen::cylinder_ogrid(ni, nj, nk, r0, r1, z0, z1, ratio), ogrid_faces(wall, bc_kind("symmetry")), file);
}

Block plate_block(int ni, int nj, int nk, double a, double mu1, double z0, double z1, Bc outer, const std::string& file) {
  std::array<FaceBc, 6> bc;
  bc[0].type = bc[1].type = bc_kind("periodic");
  bc[2].type = bc_kind("slit");
  bc[3].type = bc[4].type = bc[5].type = outer;
  return make_block(meshgen::plate_ogrid(ni, nj, nk, a, mu1, z0, z1), bc, file);
}

Block sphere_block(const meshgen::SphereSpec& s, bool wall, const std::string& file) {
  return make_block(meshgen::sphere(s), ogrid_faces(wall, bc_kind("axis")), file);
}

Block background_block(std::array<int, 3> n, std::array<double, 3> lo, std::array<double, 3> hi, double cluster, bool symmetric_z,
                       const std::string& file) {
  meshgen::BoxSpec s;
  s.n = n;
  s.lo = lo;
  s.hi = hi;
  s.cluster = {cluster, cluster, 0.0};
  std::array<FaceBc, 6> bc;   // Dirichlet: boundary nodes hold their values
  if (symmetric_z) bc[4].type = bc[5].type = bc_kind("symmetry");
  return make_block(meshgen::box(s, "background"), bc, file);
}

}  // namespace flapsim::flow
