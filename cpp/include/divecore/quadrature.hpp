/// @file quadrature.hpp Gauss-Legendre quadrature on [0, 1].
#pragma once

#include <cmath>
#include <vector>

#include "precondition.hpp"

namespace divecore {

/// Nodes and weights of the n-point Gauss-Legendre rule on [0, 1]: exact for polynomials of
/// degree 2n - 1. Nodes by Newton's method on P_n from Tricomi's initial guesses.
struct GaussLegendre {
  std::vector<double> nodes, weights;

  explicit GaussLegendre(int n) : nodes(n), weights(n) {
    DIVECORE_REQUIRE(n >= 1, "GaussLegendre", "n must be at least 1");
    const double pi = 3.14159265358979323846;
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

}  // namespace divecore
