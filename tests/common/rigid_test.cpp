// common/rigid.hpp: the one rigid motion of graph/, flow/ and flight/. Composition is checked
// against a hand-differentiated closed form (DESIGN lesson: moving-grid composition with a
// pure-rotation case), inversion by composing a motion with its inverse.
#include <gtest/gtest.h>

#include <cmath>

#include "common/rigid.hpp"

using namespace flapsim;

namespace {

RigidMotion rot_z(double a, double rate) {   // about z through the origin, constant rate
  RigidMotion m;
  m.R = {{{std::cos(a), -std::sin(a), 0}, {std::sin(a), std::cos(a), 0}, {0, 0, 1}}};
  m.omega = {0, 0, rate};
  return m;
}
RigidMotion rot_x(double a, double rate) {
  RigidMotion m;
  m.R = {{{1, 0, 0}, {0, std::cos(a), -std::sin(a)}, {0, std::sin(a), std::cos(a)}}};
  m.omega = {rate, 0, 0};
  return m;
}

// Round-off of a few operations on O(1) numbers (every closed-form term below is O(1)).
constexpr double tol = 1e-13;

void expect_near(const Array3& a, const Array3& b, double t, const char* what) {
  for (int c = 0; c < 3; ++c) EXPECT_NEAR(a[std::size_t(c)], b[std::size_t(c)], t) << what << " component " << c;
}

}  // namespace

// A body spinning about z at Ω, a wing hinged at (d, 0, 0) of the body flapping about the
// body's x axis at ω; the wing point x̂ = (0, 1, 0). With a = Ωt, b = ωt:
//   x = (d cos a − cos b sin a, d sin a + cos b cos a, sin b), and its first and second time
// derivatives written out by hand.
TEST(RigidMotion, PureRotationCompositionMatchesTheClosedForm) {
  const double W = 0.7, w = 2.3, d = 0.4;
  for (double t : {0.0, 0.31, 1.7}) {
    const double a = W * t, b = w * t, ca = std::cos(a), sa = std::sin(a), cb = std::cos(b), sb = std::sin(b);
    RigidMotion wing = rot_x(b, w);
    wing.X0 = {d, 0, 0};
    const RigidMotion m = compose(rot_z(a, W), wing);
    const Array3 xh{0, 1, 0}, x = m.apply(xh);
    expect_near(x, {d * ca - cb * sa, d * sa + cb * ca, sb}, tol, "position");
    expect_near(m.velocity(x),
                {-d * W * sa + w * sb * sa - W * cb * ca, d * W * ca - w * sb * ca - W * cb * sa, w * cb}, tol, "velocity");
    expect_near(m.acceleration(x),
                {-d * W * W * ca + (w * w + W * W) * cb * sa + 2 * w * W * sb * ca,
                 -d * W * W * sa - (w * w + W * W) * cb * ca + 2 * w * W * sb * sa, -w * w * sb},
                tol, "acceleration");
    expect_near(m.omega, {w * ca, w * sa, W}, tol, "angular velocity");   // Ω ez + Rz(a) ω ex
    expect_near(m.to_local(x), xh, tol, "back to the wing frame");
  }
}
