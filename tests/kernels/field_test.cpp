// kernels::Layout leaves room for simd_for_padded: a line's last whole SIMD batch, plus the
// one-node reach of the stencils past it, stays inside that line's own storage (else a padded
// write lands in the next line, which another task may be computing).
#include <gtest/gtest.h>

#include "kernels/field.hpp"
#include "kernels/simd.hpp"

using namespace flapsim::kernels;

TEST(Layout, PaddedLineStaysInItsOwnStorage) {
  for (int ni = 1; ni <= 200; ++ni) {
    const Layout L(ni, 3, 3);
    const long line_start = L.at(-ng, 1, 1), line_end = line_start + L.ld;   // [start, end) of line (j, k) = (1, 1)
    const long last = L.at(0, 1, 1) + long(padded_count(std::size_t(ni))) - 1 + 1;   // last padded lane + 1 node of reach
    EXPECT_LT(last, line_end) << "ni " << ni << ", ld " << L.ld;
    EXPECT_EQ(L.ld % 8, 0) << "ni " << ni;
  }
}
