/// @file ode_dense.hpp Dense output on a Dormand-Prince step (Hairer's 4th-order continuous extension) and event location on it.
#pragma once

#include <Eigen/Core>
#include <cmath>
#include <optional>

#include "ode_stepper.hpp"
#include "precondition.hpp"

namespace divecore::ode {

/// Hairer's continuous extension of DOPRI5 (CONTD5; HNW I, sec. II.6): on the step from t_n with
/// size h and theta = (t - t_n) / h in [0, 1],
///   y(t) = r1 + theta (r2 + (1 - theta) (r3 + theta (r4 + (1 - theta) r5))),
///   r1 = y_n, r2 = y_{n+1} - y_n, r3 = h k1 - r2, r4 = r2 - h k7 - r3, r5 = h sum_j d_j k_j.
/// It interpolates y_n, y_{n+1}, h k1 and h k7 (so it is C^1 across steps) and has order 4: its
/// local error is O(h^5) for every theta.
namespace dormand_prince {
inline constexpr double d1 = -12715105075.0 / 11282082432, d3 = 87487479700.0 / 32700410799,
                        d4 = -10690763975.0 / 1880347072, d5 = 701980252875.0 / 199316789632,
                        d6 = -1453857185.0 / 822651844, d7 = 69997945.0 / 29380423;
}  // namespace dormand_prince

/// The dense output of one accepted step: y(t) for t between t_begin and t_end. Normally
/// t_end = t_begin + h; when a terminal event stops the integration inside the step, t_end is the
/// event time (the polynomial is still defined on the whole step).
template <class State>
class DenseSegment {
 public:
  DenseSegment() = default;

  /// Builds the continuous extension of an accepted step (5 vector operations, no rhs calls).
  explicit DenseSegment(const Step<State>& step) { assign(step); }

  void assign(const Step<State>& step) {
    using namespace dormand_prince;
    const auto& k = step.k;
    const double h = step.h;
    t_begin_ = step.t;
    h_ = h;
    t_end_ = step.t + h;
    r1_ = step.y;
    r2_ = step.y_new - step.y;
    r3_ = h * k[0] - r2_;
    r4_ = r2_ - h * k[6] - r3_;
    r5_ = h * (d1 * k[0] + d3 * k[2] + d4 * k[3] + d5 * k[4] + d6 * k[5] + d7 * k[6]);
    y_end_ = step.y_new;
  }

  double t_begin() const { return t_begin_; }
  double t_end() const { return t_end_; }
  double step() const { return h_; }  ///< the signed step size h of the underlying step

  /// y(t) into y. Meant for t between t_begin and t_begin + h; outside it extrapolates.
  void evaluate(double t, State& y) const {
    const double theta = (t - t_begin_) / h_, theta1 = 1 - theta;
    y = r1_ + theta * (r2_ + theta1 * (r3_ + theta * (r4_ + theta1 * r5_)));
  }
  State operator()(double t) const {
    State y;
    evaluate(t, y);
    return y;
  }

  /// The end points exactly: y(t_begin) = y_n and y(t_begin + h) = y_{n+1}.
  const State& y_begin() const { return r1_; }
  const State& y_step_end() const { return y_end_; }

  /// Ends the segment at t (between t_begin and t_begin + h): used at a terminal event.
  void truncate(double t) { t_end_ = t; }

 private:
  double t_begin_ = 0, h_ = 1, t_end_ = 1;
  State r1_, r2_, r3_, r4_, r5_, y_end_;
};

namespace detail {

/// Whether g changes from g_a to g_b in the given direction: rising (+1) from g_a < 0 to
/// g_b >= 0, falling (-1) from g_a > 0 to g_b <= 0, either (0). A zero at the start is no crossing.
inline bool crosses(double g_a, double g_b, int direction) {
  const bool rising = g_a < 0 && g_b >= 0, falling = g_a > 0 && g_b <= 0;
  return direction > 0 ? rising : direction < 0 ? falling : rising || falling;
}

/// Root of g(t, y(t)) in the bracket (a, b] of the segment, g(a) = g_a != 0 and g(b) = g_b of the
/// other sign or 0, by the Illinois variant of regula falsi with bisection as safeguard (whenever
/// three iterations fail to halve the bracket, or the secant point leaves it). Returns the end
/// of the final bracket on the far side (g has crossed there), within time_tolerance of the root;
/// time_tolerance = 0 iterates until the bracket cannot shrink in floating point.
template <class State, class G>
double refine_root(const DenseSegment<State>& segment, G& g, double a, double g_a, double b, double g_b,
                   double time_tolerance) {
  if (g_b == 0) return b;
  const bool positive_a = g_a > 0;
  const auto crossed = [positive_a](double v) { return positive_a ? v <= 0 : v >= 0; };
  State y;
  int side = 0;  // which end was kept last: -1 the far end b moved, +1 the near end a moved
  double width_before = std::abs(b - a);
  for (int iteration = 0; iteration < 200; ++iteration) {
    const double width = std::abs(b - a);
    if (width <= time_tolerance) break;
    double c = b - g_b * (b - a) / (g_b - g_a);
    const bool inside = (c - a) * (c - b) < 0;
    if (!inside || (iteration % 3 == 2 && width > 0.5 * width_before)) {
      c = a + 0.5 * (b - a);
      if (iteration % 3 == 2) width_before = width;
    } else if (iteration % 3 == 2) {
      width_before = width;
    }
    if (c == a || c == b) break;  // the bracket is two adjacent doubles
    segment.evaluate(c, y);
    const double g_c = g(c, static_cast<const State&>(y));
    if (crossed(g_c)) {
      b = c;
      g_b = g_c;
      if (g_c == 0) break;
      if (side == -1) g_a *= 0.5;  // Illinois: the near end stuck twice, halve its value
      side = -1;
    } else {
      a = c;
      g_a = g_c;
      if (side == +1) g_b *= 0.5;
      side = +1;
    }
  }
  return b;
}

}  // namespace detail

/// Event location on a dense segment: the earliest t in (t_begin, t_end] (in the direction of
/// integration) where g(t, y(t)) crosses zero in the given direction (+1 rising, -1 falling,
/// 0 both), or nothing. g is a callable `double g(double t, const State& y)`; g_begin = g at
/// t_begin, g_end = g at t_end (the caller has them from the neighbouring steps). The sign is
/// checked at `samples` equally spaced subintervals (1: the ends only; more finds pairs of roots
/// inside one step), the first bracket is refined to time_tolerance (see detail::refine_root).
/// Preconditions: direction in {-1, 0, 1}, time_tolerance >= 0, samples >= 1 (not checked here:
/// this is the hot path; integrate() checks its options).
template <class State, class G>
std::optional<double> locate_event(const DenseSegment<State>& segment, G&& g, int direction, double time_tolerance,
                                   double g_begin, double g_end, int samples = 1) {
  const double t0 = segment.t_begin(), span = segment.t_end() - t0;
  double a = t0, g_a = g_begin;
  State y;
  for (int i = 1; i <= samples; ++i) {
    double b = segment.t_end(), g_b = g_end;
    if (i < samples) {
      b = t0 + span * (static_cast<double>(i) / samples);
      segment.evaluate(b, y);
      g_b = g(b, static_cast<const State&>(y));
    }
    if (detail::crosses(g_a, g_b, direction)) return detail::refine_root(segment, g, a, g_a, b, g_b, time_tolerance);
    a = b;
    g_a = g_b;
  }
  return std::nullopt;
}

}  // namespace divecore::ode
