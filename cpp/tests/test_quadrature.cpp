// Gauss-Kronrod (7, 15), adaptive integration, and the area and winding of paths near the pole.
#include <divecore/divecore.hpp>

#include <cmath>

#include "check.hpp"

using namespace divecore;
using Scalar = Eigen::Matrix<double, 1, 1>;

namespace {

template <class F>
std::pair<double, double> kronrod_and_gauss(F f, double a, double b) {
  const auto [k, g] = gauss_kronrod15<Scalar>([&](double x) { return Scalar(f(x)); }, a, b);
  return {k[0], g[0]};
}

void test_degrees_of_exactness() {
  // On [-1, 2]: the Kronrod rule is exact to degree 22, the embedded Gauss rule to degree 13.
  for (int n = 0; n <= 22; ++n) {
    const double exact = (std::pow(2.0, n + 1) - std::pow(-1.0, n + 1)) / (n + 1);
    const auto [k, g] = kronrod_and_gauss([n](double x) { return std::pow(x, n); }, -1.0, 2.0);
    CHECK_CLOSE(k, exact, 1e-14);
    if (n <= 13) CHECK_CLOSE(g, exact, 1e-14);
  }
  // ... and no further: the constants are the right ones, not merely a consistent set.
  const auto [k14, g14] = kronrod_and_gauss([](double x) { return std::pow(x, 14); }, -1.0, 1.0);
  CHECK_CLOSE(k14, 2.0 / 15, 1e-15);
  CHECK(std::abs(g14 - 2.0 / 15) > 1e-6);
  const auto [k24, g24] = kronrod_and_gauss([](double x) { return std::pow(x, 24); }, -1.0, 1.0);
  CHECK(std::abs(k24 - 2.0 / 25) > 1e-10);
  (void)g24;
}

void test_adaptive() {
  const auto one = [](auto f) { return [f](double x) { return Scalar(f(x)); }; };
  // smooth: one panel suffices
  CHECK_CLOSE(integrate_adaptive(one([](double x) { return std::sin(x); }), 0.0, M_PI, Scalar(1e-14), 0.0, 1)[0], 2.0,
              1e-15);
  // a peak of width d far from any panel boundary: int d / (d^2 + (x - c)^2) = atan((b - c) / d) - atan((a - c) / d),
  // resolved in O(log(1 / d)) panels by the relative part of the tolerance
  for (double d : {1e-3, 1e-6}) {
    const double c = 0.3141592653589793;
    const double exact = std::atan((2 - c) / d) - std::atan((-1 - c) / d);
    long calls = 0;
    const double value = integrate_adaptive(one([&](double x) { return ++calls, d / (d * d + (x - c) * (x - c)); }),
                                            -1.0, 2.0, Scalar(1e-13), 1e-13, 3)[0];
    CHECK_CLOSE(value, exact, 1e-13);
    CHECK(calls < 15 * 1000);
  }
  {
    // narrower than the rounding of the nodes can resolve to 1e-13: the work stays within the budget
    long calls = 0;
    const double d = 1e-12, c = 0.3141592653589793;
    const double value = integrate_adaptive(one([&](double x) { return ++calls, d / (d * d + (x - c) * (x - c)); }),
                                            -1.0, 2.0, Scalar(1e-13), 1e-13, 3, 40, 500)[0];
    CHECK(std::isfinite(value) && calls <= 15 * (3 + 500 + 62));  // + the panels still pending when the budget ran out
  }
  // vector-valued: each component to its own tolerance
  const Eigen::Vector2d both = integrate_adaptive(
      [](double x) { return Eigen::Vector2d(std::exp(x), 1e6 * std::cos(x)); }, 0.0, 1.0, Eigen::Vector2d(1e-14, 1e-8), 0.0, 1);
  CHECK_CLOSE(both[0], std::exp(1.0) - 1, 1e-15);
  CHECK_CLOSE(both[1], 1e6 * std::sin(1.0), 1e-14);
  // preconditions
  const auto f = one([](double x) { return x; });
  CHECK_THROWS_WITH(integrate_adaptive(f, 1.0, 0.0, Scalar(1e-10), 0.0, 1), std::domain_error, "a < b");
  CHECK_THROWS_WITH(integrate_adaptive(f, 0.0, NAN, Scalar(1e-10), 0.0, 1), std::invalid_argument, "a < b");
  CHECK_THROWS_WITH(integrate_adaptive(f, 0.0, 1.0, Scalar(0.0), 0.0, 1), std::domain_error, "tolerances");
  CHECK_THROWS_WITH(integrate_adaptive(f, 0.0, 1.0, Scalar(1e-10), 0.0, 0), std::domain_error, "panels");
  CHECK_THROWS_WITH(integrate_adaptive(f, 0.0, 1.0, Scalar(1e-10), 0.0, 1, 61), std::domain_error, "max_depth");
}

void test_area_and_winding_near_the_pole() {
  // An arc L(u) = R_x(theta u) L0 passing the body z axis at distance ~delta l: the longitude
  // sweeps ~pi within du ~ delta / theta. The winding is the unwrapped change of atan2(L_y, L_x);
  // the area -l int L_z dlambda is checked against a composite Simpson rule fine enough for the peak.
  const double l = 100, theta = 1.2;
  for (double delta : {1e-2, 1e-4, 1e-5}) {
    const Eigen::Vector3d L0 = l * Eigen::Vector3d(delta, -std::sin(0.5), std::cos(0.5)).normalized();
    const auto path = [&](double u) {
      const Eigen::Vector3d L = rotation_x(u * theta) * L0;
      return std::make_pair(L, Eigen::Vector3d(theta * Eigen::Vector3d::UnitX().cross(L)));
    };
    const auto [area, winding] = detail::area_and_winding(path, l, 4);
    const Eigen::Vector3d L1 = path(1.0).first;
    double turn = std::atan2(L1.y(), L1.x()) - std::atan2(L0.y(), L0.x());
    turn -= 2 * M_PI * std::round(turn / (2 * M_PI));  // the arc turns by less than pi
    CHECK_CLOSE(winding, turn, 1e-12);
    const int n = 4000000;
    double simpson = 0;
    for (int i = 0; i <= n; ++i) {
      const auto [L, Ldot] = path(static_cast<double>(i) / n);
      const double rate = -l * L.z() * (L.x() * Ldot.y() - L.y() * Ldot.x()) / (L.x() * L.x() + L.y() * L.y());
      simpson += (i == 0 || i == n ? 1 : (i % 2 ? 4 : 2)) * rate;
    }
    simpson /= 3.0 * n;
    CHECK_CLOSE(area / (l * l), simpson / (l * l), 1e-10);
    // The kick's closed form (dynamics.hpp) for the same arc.
    const auto [kick_area, kick_winding] = detail::kick_area_and_winding(L0, L1, theta, l);
    CHECK_CLOSE(kick_winding, turn, 1e-12);
    CHECK_CLOSE(kick_area / (l * l), simpson / (l * l), 1e-10);
  }
}

}  // namespace

int main() {
  test_degrees_of_exactness();
  test_adaptive();
  test_area_and_winding_near_the_pole();
  return divecore::test::report("test_quadrature");
}
