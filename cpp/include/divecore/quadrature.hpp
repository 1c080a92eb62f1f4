/// @file quadrature.hpp Gauss-Legendre quadrature on [0, 1]; adaptive Gauss-Kronrod (7, 15).
#pragma once

#include <Eigen/Core>
#include <array>
#include <cmath>
#include <utility>
#include <vector>

#include "constants.hpp"
#include "precondition.hpp"

namespace divecore {

/// Nodes and weights of the n-point Gauss-Legendre rule on [0, 1]: exact for polynomials of
/// degree 2n - 1. Nodes by Newton's method on P_n from Tricomi's initial guesses.
struct GaussLegendre {
  std::vector<double> nodes, weights;

  explicit GaussLegendre(int n) : nodes(n), weights(n) {
    DIVECORE_REQUIRE_IN(n >= 1, "GaussLegendre", "n = " + std::to_string(n) + " is outside [1, inf)");
    for (int i = 0; i < (n + 1) / 2; ++i) {
      double x = std::cos(pi * (i + 0.75) / (n + 0.5));
      double derivative = 1;
      for (int iteration = 0; iteration < 100; ++iteration) {
        double p0 = 1, p1 = x;  // P_0, P_1; recurrence (k+1) P_{k+1} = (2k+1) x P_k - k P_{k-1}
        for (int k = 1; k < n; ++k) {
          const double p2 = ((2 * k + 1) * x * p1 - k * p0) / (k + 1);
          p0 = p1;
          p1 = p2;
        }
        derivative = n * (x * p1 - p0) / (x * x - 1);
        const double step = p1 / derivative;
        x -= step;
        if (std::abs(step) <= 1e-16) break;
      }
      const double w = 2 / ((1 - x * x) * derivative * derivative);
      nodes[i] = 0.5 * (1 - x);
      nodes[n - 1 - i] = 0.5 * (1 + x);
      weights[i] = weights[n - 1 - i] = 0.5 * w;
    }
  }

  /// int_0^1 f(s) ds.
  template <class F>
  double integrate(F&& f) const {
    double sum = 0;
    for (std::size_t i = 0; i < nodes.size(); ++i) sum += weights[i] * f(nodes[i]);
    return sum;
  }
};

namespace detail {

/// The (7, 15) Gauss-Kronrod pair on [-1, 1]: the Kronrod nodes +-x[k] with weights kronrod[k];
/// the odd k are the 7-point Gauss nodes, with weights gauss[k / 2] (x[7] = 0 has gauss[3]).
inline constexpr std::array<double, 8> kronrod_nodes = {
    0.991455371120812639206854697526329, 0.949107912342758524526189684047851, 0.864864423359769072789712788640926,
    0.741531185599394439863864773280788, 0.586087235467691130294144845693013, 0.405845151377397166906606412076961,
    0.207784955007898467600689403773245, 0.0};
inline constexpr std::array<double, 8> kronrod_weights = {
    0.022935322010529224963732008058970, 0.063092092629978553290700663189204, 0.104790010322250183839876322541518,
    0.140653259715525918745189590510238, 0.169004726639267902826583426598550, 0.190350578064785409913256402421014,
    0.204432940075298892414161999234649, 0.209482141084727828012999174891714};
inline constexpr std::array<double, 4> gauss_weights = {
    0.129484966168869693270611432679082, 0.279705391489276667901467771423780, 0.381830050505118944950369775488975,
    0.417959183673469387755102040816327};

}  // namespace detail

/// int_a^b f for f: double -> Value (a fixed-size Eigen vector) by the (7, 15) Gauss-Kronrod pair:
/// {Kronrod (exact to degree 22), embedded Gauss (degree 13)} from the same 15 evaluations.
template <class Value, class F>
std::pair<Value, Value> gauss_kronrod15(F&& f, double a, double b) {
  const double centre = 0.5 * (a + b), half = 0.5 * (b - a);
  const Value middle = f(centre);
  Value kronrod = detail::kronrod_weights[7] * middle;
  Value gauss = detail::gauss_weights[3] * middle;
  for (int k = 0; k < 7; ++k) {
    const Value pair = f(centre - half * detail::kronrod_nodes[k]) + f(centre + half * detail::kronrod_nodes[k]);
    kronrod += detail::kronrod_weights[k] * pair;
    if (k % 2 == 1) gauss += detail::gauss_weights[k / 2] * pair;
  }
  return {half * kronrod, half * gauss};
}

/// int_a^b f, f: double -> Value (a fixed-size Eigen vector), by adaptive bisection from `panels`
/// equal panels: a panel [u, v] with Kronrod value K and Gauss value G is accepted once, in every
/// component, |K - G| <= absolute (v - u) / (b - a) + relative |K| (|K - G| is the Gauss rule's
/// error estimate, which overstates the Kronrod rule's); the relative part lets a narrow peak be
/// resolved in O(log(1 / width)) panels. Refinement also stops after `max_depth` bisections or
/// once `budget` panels beyond the first `panels` have been evaluated (then each panel still pending
/// is evaluated once more and kept; in all at most panels + budget + 61 panels: an integrable singularity,
/// or rounding noise above the tolerance: the Kronrod values are kept and the work stays bounded).
/// Preconditions: a < b finite; absolute > 0 in every component; relative >= 0; panels >= 1;
/// 0 <= max_depth <= 60; budget >= 0. Allocates nothing.
template <class Value, class F>
Value integrate_adaptive(F&& f, double a, double b, const Value& absolute, double relative, int panels,
                         int max_depth = 40, long budget = 4096) {
  DIVECORE_REQUIRE(std::isfinite(a) && std::isfinite(b), "integrate_adaptive", "needs finite a < b");
  DIVECORE_REQUIRE_IN(a < b, "integrate_adaptive", "needs finite a < b");
  DIVECORE_REQUIRE(absolute.allFinite() && std::isfinite(relative), "integrate_adaptive",
                   "tolerances must be > 0 (absolute) and >= 0 (relative)");
  DIVECORE_REQUIRE_IN((absolute.array() > 0).all() && relative >= 0, "integrate_adaptive",
                      "tolerances must be > 0 (absolute) and >= 0 (relative)");
  DIVECORE_REQUIRE_IN(panels >= 1 && max_depth >= 0 && max_depth <= 60, "integrate_adaptive",
                      "needs panels >= 1 and max_depth in [0, 60]");
  DIVECORE_REQUIRE_IN(budget >= 0, "integrate_adaptive", "needs a budget >= 0");
  struct Panel {
    double u, v;
    int depth;
  };
  std::array<Panel, 62> pending;  // depth-first: one more panel per level
  Value sum = Value::Zero(absolute.size());
  long evaluated = 0;
  for (int p = 0; p < panels; ++p) {
    int size = 0;
    pending[size++] = {a + (b - a) * p / panels, p + 1 == panels ? b : a + (b - a) * (p + 1) / panels, 0};
    while (size > 0) {
      const Panel panel = pending[--size];
      const auto [kronrod, gauss] = gauss_kronrod15<Value>(f, panel.u, panel.v);
      ++evaluated;
      const double share = (panel.v - panel.u) / (b - a);
      const double middle = 0.5 * (panel.u + panel.v);
      const bool resolved =
          ((kronrod - gauss).array().abs() <= share * absolute.array() + relative * kronrod.array().abs()).all();
      if (resolved || panel.depth >= max_depth || evaluated >= panels + budget || !(panel.u < middle && middle < panel.v)) {
        sum += kronrod;
      } else {
        pending[size++] = {middle, panel.v, panel.depth + 1};
        pending[size++] = {panel.u, middle, panel.depth + 1};
      }
    }
  }
  return sum;
}

}  // namespace divecore
