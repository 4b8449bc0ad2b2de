#include "graph/bin_index.hpp"

namespace flapsim::graph {

// Cubic bins of the volume per `per_bin` items, then rounded up to whole bins per axis.
void BinIndex::layout(long items, double per_bin) {
  double ext[3], vol = 1;
  for (int d = 0; d < 3; ++d) { ext[d] = std::max(hi_[d] - lo_[d], 1e-12); vol *= ext[d]; }
  const double h = std::cbrt(vol / std::max(1.0, double(items) / per_bin));
  for (int d = 0; d < 3; ++d) {
    nb_[d] = std::clamp(int(std::ceil(ext[d] / h)), 1, 128);
    bh_[d] = ext[d] / nb_[d];
  }
}

}  // namespace flapsim::graph
