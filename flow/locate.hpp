#pragma once
// Point location in a curvilinear block: the cell containing a point and its trilinear local
// coordinates, by Newton inversion of the trilinear map of the cell (used by probes; the
// overset donor search builds on the same inversion).
#include <array>

#include "flow/block.hpp"

namespace flapsim::flow {

struct CellHit {
  bool found = false;
  int i = 0, j = 0, k = 0;        // base node of the cell (may be -1 or n-1 into periodic ghosts)
  double s[3] = {0, 0, 0};        // local coordinates in [0, 1]³
};

// The trilinear map of one cell, x(s) = Σ_c w_c(s) X_c, expanded once into its polynomial
// x = a0 + a1 s0 + a2 s1 + a3 s2 + a4 s0 s1 + a5 s0 s2 + a6 s1 s2 + a7 s0 s1 s2, so that a
// Newton iteration costs a few dozen flops instead of a sum over the eight corners.
struct TrilinearCell {
  double a[8][3];
  TrilinearCell(const kernels::FieldSet& x, const kernels::Layout& L, int i, int j, int k);
  // Newton from the cell centre, s left unclamped (outside [0, 1]³ when the point is outside
  // the cell: the direction of the cell that holds it). False when it diverged (|s| > 10) or
  // the Jacobian is singular; s then holds the last iterate.
  bool solve(const std::array<double, 3>& p, double s[3]) const;
};

// Trilinear inversion in one cell: true if the point lies in it (within tol); s clamped to [0, 1]³.
bool invert_trilinear(const kernels::FieldSet& x, const kernels::Layout& L, int i, int j, int k,
                      const std::array<double, 3>& p, double s[3], double tol = 1e-9);

// Searches the block (brute-force nearest node, then the cells around it). Not a hot path.
CellHit locate(const Block& b, const std::array<double, 3>& p);

// Trilinear interpolation of array `a` in a located cell.
double interpolate(const kernels::Layout& L, const double* a, const CellHit& h);

}  // namespace flapsim::flow
