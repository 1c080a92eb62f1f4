/// @file ode_integrate.hpp The adaptive Dormand-Prince 5(4) driver: integrate y' = f(t, y) from t0 to t_end with error control, dense output and a terminal event.
#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <string>
#include <type_traits>
#include <utility>

#include "ode_control.hpp"
#include "ode_dense.hpp"
#include "ode_stepper.hpp"
#include "precondition.hpp"

namespace divecore::ode {

/// Options of integrate(). Every default is DOPRI5's unless noted.
template <class State>
struct Options {
  Tolerance<State> rtol = 1e-6;  ///< relative tolerance, scalar or per component, > 0
  Tolerance<State> atol = 1e-6;  ///< absolute tolerance, scalar or per component, > 0
  double initial_step = 0;       ///< |h| of the first step; 0: automatic (Hairer's initial_step)
  double max_step = 0;           ///< largest |h|; 0: |t_end - t0|
  double min_step = 0;           ///< h_min: step_too_small once the controller asks for |h| < h_min
  long max_steps = 100000;       ///< most step attempts (accepted + rejected), >= 1
  ControllerParameters controller;
};

/// A terminal event: integration stops at the first t where g(t, y(t)) crosses zero in the
/// given direction, counted along the integration (so backwards in time when t_end < t0):
/// +1 rising (from g < 0 to g >= 0), -1 falling (from g > 0 to g <= 0), 0 both. The crossing is
/// located on the dense output to time_tolerance (the reported time lies on the far side, within
/// time_tolerance of the root of the interpolant). g is a callable, invoked as const,
/// `double g(double t, const State& y)`. A zero of g at t0 itself is no event. The sign of g is
/// checked at `samples` equally spaced points per step (1: the step ends only).
template <class G>
struct Event {
  G g;
  int direction = 0;
  double time_tolerance = 1e-12;
  int samples = 1;

  explicit Event(G function, int direction_ = 0, double time_tolerance_ = 1e-12, int samples_ = 1)
      : g(std::move(function)), direction(direction_), time_tolerance(time_tolerance_), samples(samples_) {}
};

/// No event: integrate() without an Event argument.
struct NoEvent {};
/// No observer: integrate() without an observer argument.
struct NoObserver {
  template <class Segment>
  void operator()(const Segment&) const {}
};

enum class Status {
  success,           ///< reached t_end
  step_too_small,    ///< |h| fell below h_min or below 10 eps |t| (e.g. a blow-up or a singularity)
  too_many_steps,    ///< max_steps attempts without reaching t_end
  stopped_by_event,  ///< the terminal event fired; t = t_event
};

inline const char* to_string(Status status) {
  switch (status) {
    case Status::success: return "success";
    case Status::step_too_small: return "step_too_small";
    case Status::too_many_steps: return "too_many_steps";
    case Status::stopped_by_event: return "stopped_by_event";
  }
  return "unknown";
}

/// What integrate() returns. Invariant (FSAL): rhs_calls = 1 + [automatic initial step]
/// + 6 (accepted_steps + rejected_steps), or 0 when t_end = t0 (nothing to do).
template <class State>
struct Result {
  Status status = Status::success;
  double t = 0;               ///< where the integration ended (t_end on success)
  State y;                    ///< y(t)
  double last_step = 0;       ///< signed size of the last accepted step (0 if none), e.g. to restart
  bool event_found = false;   ///< the terminal event fired (status stopped_by_event)
  double event_t = std::numeric_limits<double>::quiet_NaN();
  State event_y = State::Constant(std::numeric_limits<double>::quiet_NaN());
  long rhs_calls = 0;
  long accepted_steps = 0;
  long rejected_steps = 0;
};

namespace detail {

/// Throws std::invalid_argument if v is not finite, else std::domain_error "fn: arg = v is outside
/// range" unless ok (the message is built only then: a successful check allocates nothing).
inline void require_within(bool ok, const char* fn, const char* arg, double v, const char* range) {
  divecore::detail::require_finite(fn, arg, v);
  divecore::detail::require_in(ok, fn, arg, v, range);
}

template <class State>
void validate_options(const char* fn, double t0, const State& y0, double t_end, const Options<State>& options) {
  divecore::detail::require_finite(fn, "t0", t0);
  divecore::detail::require_finite(fn, "t_end", t_end);
  for (int i = 0; i < y0.size(); ++i) {
    if (!std::isfinite(y0[i])) {
      const std::string arg = "y0[" + std::to_string(i) + "]";
      divecore::detail::require_finite(fn, arg.c_str(), y0[i]);
    }
  }
  options.rtol.validate(fn, "rtol");
  options.atol.validate(fn, "atol");
  require_within(options.initial_step >= 0, fn, "initial_step", options.initial_step, "[0, inf)");
  require_within(options.max_step >= 0, fn, "max_step", options.max_step, "[0, inf)");
  require_within(options.min_step >= 0, fn, "min_step", options.min_step, "[0, inf)");
  if (options.max_steps < 1) {
    divecore::detail::fail_range(fn, "max_steps = " + std::to_string(options.max_steps) + " is outside [1, inf)");
  }
  options.controller.validate(fn);
}

template <class G>
void validate_event(const char* fn, const Event<G>& event) {
  if (event.direction != -1 && event.direction != 0 && event.direction != 1) {
    divecore::detail::require(false, fn, "event direction = " + std::to_string(event.direction) + " is not -1, 0 or +1");
  }
  require_within(event.time_tolerance >= 0, fn, "event time_tolerance", event.time_tolerance, "[0, inf)");
  if (event.samples < 1) {
    divecore::detail::fail_range(fn, "event samples = " + std::to_string(event.samples) + " is outside [1, inf)");
  }
}

/// The driver behind both integrate() overloads; EventT is Event<G> or NoEvent.
template <class State, class Rhs, class EventT, class Observer>
Result<State> integrate(Rhs& rhs, double t0, const State& y0, double t_end, const EventT& event,
                        const Options<State>& options, Observer& observer) {
  constexpr bool has_event = !std::is_same_v<EventT, NoEvent>;
  constexpr bool has_observer = !std::is_same_v<std::decay_t<Observer>, NoObserver>;
  constexpr double eps = std::numeric_limits<double>::epsilon();

  Result<State> result;
  result.t = t0;
  result.y = y0;
  if (t_end == t0) return result;

  const double direction = t_end > t0 ? 1.0 : -1.0;
  const double span = std::abs(t_end - t0);
  const double h_max = options.max_step > 0 ? std::min(options.max_step, span) : span;

  Step<State> step;
  DenseSegment<State> segment;
  double t = t0;
  State y = y0;
  rhs(t, static_cast<const State&>(y), step.k[0]);
  result.rhs_calls = 1;

  double h;
  if (options.initial_step > 0) {
    h = direction * std::min(options.initial_step, h_max);
  } else {
    h = initial_step(rhs, t, y, step.k[0], options.rtol, options.atol, h_max, direction);
    ++result.rhs_calls;
  }

  double g_previous = 0;
  if constexpr (has_event) g_previous = event.g(t, static_cast<const State&>(y));

  StepSizeController controller(options.controller);
  bool last = false;
  for (;;) {
    if (result.accepted_steps + result.rejected_steps >= options.max_steps) {
      result.status = Status::too_many_steps;
      break;
    }
    if (std::abs(h) < options.min_step || 0.1 * std::abs(h) <= eps * std::abs(t)) {
      result.status = Status::step_too_small;
      break;
    }
    // The last step lands on t_end exactly; stretching by up to 1% avoids a tiny final step.
    if ((t + 1.01 * h - t_end) * direction >= 0) {
      h = t_end - t;
      last = true;
    }
    dormand_prince_step(rhs, t, y, h, step);
    result.rhs_calls += 6;
    const double err = error_norm(step.error, step.y, step.y_new, options.rtol, options.atol);
    double h_new;
    if (!controller.judge(err, h, h_new)) {
      ++result.rejected_steps;
      last = false;
      h = h_new;
      continue;
    }
    ++result.accepted_steps;
    result.last_step = h;
    const double t_new = last ? t_end : t + h;
    if constexpr (has_event || has_observer) {
      segment.assign(step);
      if (last) segment.truncate(t_end);
    }
    if constexpr (has_event) {
      const double g_new = event.g(t_new, static_cast<const State&>(step.y_new));
      const std::optional<double> root =
          locate_event(segment, event.g, event.direction, event.time_tolerance, g_previous, g_new, event.samples);
      if (root) {
        segment.truncate(*root);
        result.event_found = true;
        result.event_t = *root;
        result.event_y = *root == t_new ? step.y_new : segment(*root);
        if constexpr (has_observer) observer(static_cast<const DenseSegment<State>&>(segment));
        result.status = Status::stopped_by_event;
        result.t = result.event_t;
        result.y = result.event_y;
        return result;
      }
      g_previous = g_new;
    }
    if constexpr (has_observer) observer(static_cast<const DenseSegment<State>&>(segment));
    t = t_new;
    y = step.y_new;
    step.k[0] = step.k[6];  // FSAL
    if (last) {
      result.status = Status::success;
      break;
    }
    h = std::abs(h_new) > h_max ? direction * h_max : h_new;
  }
  result.t = t;
  result.y = y;
  return result;
}

}  // namespace detail

/// Integrates y' = f(t, y) from (t0, y0) to t_end (t_end < t0 integrates backwards) by the
/// Dormand-Prince 5(4) pair with local extrapolation (the 5th-order solution is propagated), the
/// PI controller and Hairer's error norm, so that every accepted step has local error norm <= 1.
///
/// - rhs: `void rhs(double t, const State& y, State& dydt)`, writes f(t, y) into dydt.
/// - State: a fixed-size Eigen column vector Eigen::Matrix<double, N, 1>. Nothing is allocated.
/// - observer (optional): `void observer(const DenseSegment<State>& segment)`, called once per
///   accepted step in order; segment(t) samples y anywhere in [segment.t_begin(), segment.t_end()]
///   without rhs calls. The segments tile [t0, result.t].
/// Preconditions (std::invalid_argument naming the argument, e.g. "integrate: rtol = -1 is
/// outside (0, inf)"): t0, t_end and y0 finite; rtol, atol finite and > 0; initial_step, max_step,
/// min_step finite and >= 0; max_steps >= 1; the controller parameters in range.
template <class State, class Rhs, class Observer = NoObserver>
Result<State> integrate(Rhs&& rhs, double t0, const State& y0, double t_end, const Options<State>& options = {},
                        Observer&& observer = {}) {
  detail::validate_options("integrate", t0, y0, t_end, options);
  return detail::integrate(rhs, t0, y0, t_end, NoEvent{}, options, observer);
}

/// As above, with a terminal event: stops with status stopped_by_event at the first crossing,
/// result.t = result.event_t and result.y = result.event_y = y(event_t) from the dense output.
/// Further preconditions: event.direction in {-1, 0, 1}, event.time_tolerance >= 0 (0: to
/// rounding), event.samples >= 1.
template <class State, class Rhs, class G, class Observer = NoObserver>
Result<State> integrate(Rhs&& rhs, double t0, const State& y0, double t_end, const Event<G>& event,
                        const Options<State>& options = {}, Observer&& observer = {}) {
  detail::validate_options("integrate", t0, y0, t_end, options);
  detail::validate_event("integrate", event);
  return detail::integrate(rhs, t0, y0, t_end, event, options, observer);
}

}  // namespace divecore::ode
