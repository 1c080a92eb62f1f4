/// @file ode_control.hpp Error control for the Dormand-Prince pair: tolerances, Hairer's error norm, the step-size controller, the initial step.
#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "precondition.hpp"

namespace divecore::ode {

/// A tolerance, either one scalar for every component or one value per component. Converts
/// implicitly from a double or from a State (any Eigen expression of its size), so `options.rtol = 1e-10;` and
/// `options.atol = State(...)` both work.
template <class State>
struct Tolerance {
  State value;
  bool uniform = true;  ///< given as one scalar (only changes how error messages name it)

  Tolerance(double v) : value(State::Constant(v)), uniform(true) {}        // NOLINT: implicit by design
  template <class Derived>
  Tolerance(const Eigen::MatrixBase<Derived>& v) : value(v), uniform(false) {}  // NOLINT: implicit by design

  /// Throws std::invalid_argument for a non-finite component, std::domain_error ("fn: rtol = -1 is
  /// outside (0, inf)", or "rtol[3] = ..." for a per-component tolerance) for one not positive.
  void validate(const char* fn, const char* name) const {
    for (int i = 0; i < value.size(); ++i) {
      const double v = value[i];
      if (std::isfinite(v) && v > 0) continue;
      const std::string arg = uniform ? std::string(name) : std::string(name) + "[" + std::to_string(i) + "]";
      detail::require_finite(fn, arg.c_str(), v);
      detail::fail_range(fn, arg + " = " + detail::format_value(v) + " is outside (0, inf)");
    }
  }
};

/// Hairer's weighted RMS norm of an error estimate (HNW I, eq. II.4.11):
///   ||err|| = sqrt( (1/n) sum_i ( err_i / sc_i )^2 ),  sc_i = atol_i + rtol_i max(|y_i|, |y_new_i|).
/// A step is acceptable when ||err|| <= 1. Non-finite input gives a non-finite norm.
template <class State>
double error_norm(const State& error, const State& y, const State& y_new, const Tolerance<State>& rtol,
                  const Tolerance<State>& atol) {
  const auto scale = atol.value.array() + rtol.value.array() * y.array().abs().max(y_new.array().abs());
  return std::sqrt((error.array() / scale).square().sum() / static_cast<double>(error.size()));
}

/// Parameters of the step-size controller; the defaults are those of Hairer's DOPRI5.
struct ControllerParameters {
  double safety = 0.9;       ///< h_new = h * clamp(safety / ||err||^(1/5 - 0.75 beta) * ||err_old||^beta)
  double min_factor = 0.2;   ///< h_new / h >= min_factor
  double max_factor = 10.0;  ///< h_new / h <= max_factor
  double beta = 0.04;        ///< PI stabilisation (Gustafsson); 0 gives the classical I controller

  /// Throws std::invalid_argument (not finite) or std::domain_error naming the first parameter
  /// outside its range: 0 < safety <= 1, 0 < min_factor <= 1 <= max_factor, 0 <= beta < 0.2.
  void validate(const char* fn) const {
    const auto check = [fn](bool ok, const char* arg, double v, const char* range) {
      detail::require_finite(fn, arg, v);
      detail::require_in(ok, fn, arg, v, range);
    };
    check(safety > 0 && safety <= 1, "safety", safety, "(0, 1]");
    check(min_factor > 0 && min_factor <= 1, "min_factor", min_factor, "(0, 1]");
    check(max_factor >= 1, "max_factor", max_factor, "[1, inf)");
    check(beta >= 0 && beta < 0.2, "beta", beta, "[0, 0.2)");
  }
};

/// The PI step-size controller of DOPRI5 (HNW I, sec. II.4; Gustafsson 1991 for the PI term).
///
/// With alpha = 1/5 - 0.75 beta and the error norm err of the step just tried:
///   accepted (err <= 1): h_new = h * clamp(safety * err^-alpha * err_old^beta, min_factor, max_factor),
///                        err_old = max(err, 1e-4); after a rejection h_new <= h (no increase);
///   rejected (err > 1 or not finite): h_new = h * max(min_factor, safety * err^(-alpha)) < h.
/// Invariant: sign(h_new) = sign(h).
class StepSizeController {
 public:
  explicit StepSizeController(const ControllerParameters& parameters = {})
      : parameters_(parameters), alpha_(0.2 - 0.75 * parameters.beta) {}

  /// Judges the step of size h with error norm err: returns whether it is accepted and sets h_new.
  bool judge(double err, double h, double& h_new) {
    const ControllerParameters& p = parameters_;
    if (!(err <= 1)) {  // rejected, or a non-finite error estimate (NaN compares false)
      const double factor = std::isfinite(err) ? std::max(p.min_factor, p.safety / std::pow(err, alpha_)) : p.min_factor;
      h_new = h * std::min(factor, 1.0);
      rejected_ = true;
      return false;
    }
    double factor = p.max_factor;
    if (err > 0) {
      factor = p.safety * std::pow(previous_error_, p.beta) / std::pow(err, alpha_);
      factor = std::clamp(factor, p.min_factor, p.max_factor);
    }
    if (rejected_) factor = std::min(factor, 1.0);
    h_new = h * factor;
    previous_error_ = std::max(err, 1e-4);
    rejected_ = false;
    return true;
  }

  const ControllerParameters& parameters() const { return parameters_; }
  bool last_rejected() const { return rejected_; }

 private:
  ControllerParameters parameters_;
  double alpha_;
  double previous_error_ = 1e-4;  ///< err_old, as DOPRI5 starts it
  bool rejected_ = false;
};

/// Hairer's automatic initial step (HNW I, sec. II.4, "Starting step size"; DOPRI5's HINIT), with
/// RMS norms ||v|| = sqrt((1/n) sum (v_i / sc_i)^2), sc_i = atol_i + rtol_i |y0_i|:
///   d0 = ||y0||, d1 = ||f0||, h0 = 0.01 d0 / d1 (1e-6 if d0 or d1 <= 1e-5),
///   one explicit Euler step y1 = y0 + h0 f0, d2 = ||f(t0 + h0, y1) - f0|| / h0,
///   h1 = (0.01 / max(d1, d2))^(1/5) (max(1e-6, 1e-3 h0) if max(d1, d2) <= 1e-15),
///   h = min(100 h0, h1, h_max), signed like direction.
/// One call of rhs. Preconditions: f0 = f(t0, y0), h_max > 0, direction = +1 or -1.
template <class State, class Rhs>
double initial_step(Rhs& rhs, double t0, const State& y0, const State& f0, const Tolerance<State>& rtol,
                    const Tolerance<State>& atol, double h_max, double direction) {
  const double n = static_cast<double>(y0.size());
  const auto scale = (atol.value.array() + rtol.value.array() * y0.array().abs()).eval();
  const double d0 = std::sqrt((y0.array() / scale).square().sum() / n);
  const double d1 = std::sqrt((f0.array() / scale).square().sum() / n);
  double h0 = (d0 <= 1e-5 || d1 <= 1e-5) ? 1e-6 : 0.01 * d0 / d1;
  h0 = std::min(h0, h_max);
  const State y1 = y0 + (direction * h0) * f0;
  State f1;
  rhs(t0 + direction * h0, y1, f1);
  const double d2 = std::sqrt(((f1 - f0).array() / scale).square().sum() / n) / h0;
  const double d12 = std::max(d1, d2);
  const double h1 = d12 <= 1e-15 ? std::max(1e-6, 1e-3 * h0) : std::pow(0.01 / d12, 0.2);
  double h = std::min({100 * h0, h1, h_max});
  if (!(h > 0)) h = std::min(1e-6, h_max);  // a non-finite f(t0 + h0, y1): start small, let control act
  return direction * h;
}

}  // namespace divecore::ode
