/// @file ode_stepper.hpp One step of the Dormand-Prince 5(4) Runge-Kutta pair: 5th-order solution, embedded error, FSAL stage.
#pragma once

#include <Eigen/Core>
#include <array>

namespace divecore::ode {

/// The Butcher tableau of Dormand & Prince (1980), "RK5(4)7M": seven stages, the 5th-order weights
/// b equal the last row of a (first same as last, FSAL: k7 = f(t + h, y_new) is the next k1), and
/// the embedded 4th-order solution differs by e = b - b^ (Hairer, Norsett & Wanner I, Table II.5.2).
namespace dormand_prince {

inline constexpr double c2 = 1.0 / 5, c3 = 3.0 / 10, c4 = 4.0 / 5, c5 = 8.0 / 9;

inline constexpr double a21 = 1.0 / 5;
inline constexpr double a31 = 3.0 / 40, a32 = 9.0 / 40;
inline constexpr double a41 = 44.0 / 45, a42 = -56.0 / 15, a43 = 32.0 / 9;
inline constexpr double a51 = 19372.0 / 6561, a52 = -25360.0 / 2187, a53 = 64448.0 / 6561, a54 = -212.0 / 729;
inline constexpr double a61 = 9017.0 / 3168, a62 = -355.0 / 33, a63 = 46732.0 / 5247, a64 = 49.0 / 176,
                        a65 = -5103.0 / 18656;
/// a7j = b_j: the 5th-order weights (b2 = b7 = 0).
inline constexpr double b1 = 35.0 / 384, b3 = 500.0 / 1113, b4 = 125.0 / 192, b5 = -2187.0 / 6784, b6 = 11.0 / 84;

/// e_j = b_j - b^_j, so that h sum_j e_j k_j = y5 - y4 (e2 = 0).
inline constexpr double e1 = 71.0 / 57600, e3 = -71.0 / 16695, e4 = 71.0 / 1920, e5 = -17253.0 / 339200,
                        e6 = 22.0 / 525, e7 = -1.0 / 40;

}  // namespace dormand_prince

/// Everything one Dormand-Prince step leaves behind: enough to accept it (y_new, error), to
/// continue (k[6] is f(t + h, y_new), the next step's k[0]) and to build the dense output.
///
/// State is a fixed-size Eigen column vector Eigen::Matrix<double, N, 1>: the struct lives on the
/// stack and a step allocates nothing.
template <class State>
struct Step {
  static_assert(State::ColsAtCompileTime == 1 && State::RowsAtCompileTime != Eigen::Dynamic,
                "divecore::ode: State must be a fixed-size column vector Eigen::Matrix<double, N, 1>");

  double t = 0;              ///< start of the step
  double h = 0;              ///< signed step size (h < 0 integrates backwards)
  State y;                   ///< y_n at t
  State y_new;               ///< the 5th-order solution y_{n+1} at t + h
  State error;               ///< the embedded error estimate y5 - y4 = h sum_j e_j k_j, O(h^5)
  std::array<State, 7> k;    ///< stage derivatives k_1 .. k_7 (k[0] = f(t, y), k[6] = f(t + h, y_new))
};

/// One Dormand-Prince 5(4) step of size h from (t, y) for y' = f(t, y).
///
/// The right-hand side is a callable `void rhs(double t, const State& y, State& dydt)` that writes
/// f(t, y) into dydt (dydt never aliases y). Preconditions: step.k[0] = f(t, y) on entry (the FSAL
/// stage of the previous step, or one call at the start); y may alias step.y or step.y_new.
/// Six calls of rhs: k_2 .. k_7.
/// On return step.t, step.h, step.y, step.y_new, step.error and step.k[1..6] hold this step.
template <class State, class Rhs>
void dormand_prince_step(Rhs& rhs, double t, const State& y, double h, Step<State>& step) {
  using namespace dormand_prince;
  auto& k = step.k;
  State& stage = step.y_new;  // the stage values live in y_new until the last stage
  step.t = t;
  step.h = h;
  step.y = y;
  const State& y0 = step.y;  // a copy: y may alias step.y_new
  stage = y0 + (h * a21) * k[0];
  rhs(t + c2 * h, stage, k[1]);
  stage = y0 + h * (a31 * k[0] + a32 * k[1]);
  rhs(t + c3 * h, stage, k[2]);
  stage = y0 + h * (a41 * k[0] + a42 * k[1] + a43 * k[2]);
  rhs(t + c4 * h, stage, k[3]);
  stage = y0 + h * (a51 * k[0] + a52 * k[1] + a53 * k[2] + a54 * k[3]);
  rhs(t + c5 * h, stage, k[4]);
  stage = y0 + h * (a61 * k[0] + a62 * k[1] + a63 * k[2] + a64 * k[3] + a65 * k[4]);
  rhs(t + h, stage, k[5]);
  step.y_new = y0 + h * (b1 * k[0] + b3 * k[2] + b4 * k[3] + b5 * k[4] + b6 * k[5]);
  rhs(t + h, step.y_new, k[6]);
  step.error = h * (e1 * k[0] + e3 * k[2] + e4 * k[3] + e5 * k[4] + e6 * k[5] + e7 * k[6]);
}

}  // namespace divecore::ode
