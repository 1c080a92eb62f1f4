/// @file scan.hpp Scans: a stage sequence evaluated over arrays or grids of stage times, l or tau_shape, on all cores.
#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <atomic>
#include <cmath>
#include <memory>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "body.hpp"
#include "dynamics.hpp"
#include "ode_control.hpp"
#include "ode_integrate.hpp"
#include "ode_stepper.hpp"
#include "precondition.hpp"
#include "rigid_orbit.hpp"
#include "stage.hpp"

namespace divecore {

/// The state a scan integrates through a move: L, int Omega . L dt, the area and the winding.
using ScanState = Eigen::Matrix<double, 6, 1>;

namespace detail {

/// d/dt of a ScanState given Omega (eq:eom, eq:cab and the area of NOTES.md).
inline void scan_rate(const ScanState& y, const Eigen::Vector3d& omega, double l, ScanState& dy) {
  const Eigen::Vector3d L = y.head<3>();
  const Eigen::Vector3d Ldot = L.cross(omega);
  dy.head<3>() = Ldot;
  dy[3] = omega.dot(L);
  const double lambda_dot = longitude_rate(L, Ldot);
  dy[4] = -l * L.z() * lambda_dot;
  dy[5] = lambda_dot;
}

inline ode::Options<ScanState> scan_options(const RunOptions& o, double l, double factor = 1) {
  ode::Options<ScanState> options;
  options.rtol = o.rtol * factor;
  ScanState atol = ScanState::Constant(o.atol * factor);
  atol.head<3>().setConstant(o.atol * factor * l);
  atol[3] = o.atol * factor * l;
  atol[4] = o.atol * factor * l * l;
  options.atol = atol;
  options.max_steps = o.max_steps;
  return options;
}

/// A move whose shape schedule is the same at every point of a scan: the Dormand-Prince steps of
/// a calibration run (at a quarter of the tolerance) are kept, with M = I^-1 and w = I^-1 A at
/// every stage node, so that a point costs two 3x3 products per right-hand side and no body model.
/// run() checks each step's embedded error estimate against the tolerance and reports failure,
/// so the caller can fall back to the adaptive integration.
class TabulatedMove {
 public:
  TabulatedMove(const Body& body, const Stage& move, const ScanState& calibration, const RunOptions& options)
      : l_(calibration.head<3>().norm()), options_(scan_options(options, l_)) {
    const StageDynamics dynamics(body, move.schedule(), l_);
    const auto rhs = [&](double t, const ScanState& y, ScanState& dy) {
      scan_rate(y, dynamics.angular_velocity(t, y.head<3>()), l_, dy);
    };
    std::vector<std::pair<double, double>> steps;
    const auto record = [&](const ode::DenseSegment<ScanState>& s) { steps.emplace_back(s.t_begin(), s.step()); };
    const ode::Result<ScanState> r =
        ode::integrate(rhs, 0.0, calibration, move.duration(), scan_options(options, l_, 0.25), record);
    if (r.status != ode::Status::success) {
      throw IntegrationError("scan: the calibration run of move '" + move.code() + "' failed (" + ode::to_string(r.status) +
                             " at t = " + detail::format_value(r.t) + " of " + detail::format_value(move.duration()) + " s)");
    }
    const auto node = [&](double t) {
      const ShapeState s = move.schedule()(t);
      const auto [inertia, shift] = body.inertia_and_momentum_shift(s.angle, s.rate);
      const Eigen::Matrix3d m = inertia.inverse();
      return Node{m, m * shift};
    };
    using namespace ode::dormand_prince;
    nodes_.push_back(node(0));
    for (const auto& [t, h] : steps) {
      for (double c : {c2, c3, c4, c5, 1.0, 1.0}) nodes_.push_back(node(t + c * h));
      steps_.push_back(h);
    }
  }

  /// Integrate y through the move on the fixed grid; false if some step misses the tolerance.
  bool run(ScanState& y, long& rhs_calls) const {
    TableRhs rhs{nodes_.data(), l_};
    ode::Step<ScanState> step;
    rhs(0, y, step.k[0]);
    double t = 0;
    for (const double h : steps_) {
      ode::dormand_prince_step(rhs, t, y, h, step);
      if (!(ode::error_norm(step.error, step.y, step.y_new, options_.rtol, options_.atol) <= 1)) return false;
      y = step.y_new;
      step.k[0] = step.k[6];
      t += h;
    }
    rhs_calls += 1 + 6 * static_cast<long>(steps_.size());
    return true;
  }

  std::size_t steps() const { return steps_.size(); }

 private:
  struct Node {
    Eigen::Matrix3d inverse;  // I^-1
    Eigen::Vector3d shift;    // I^-1 A
  };
  /// The right-hand side at the next tabulated node (the stepper calls it in node order).
  struct TableRhs {
    const Node* next;
    double l;
    void operator()(double, const ScanState& y, ScanState& dy) {
      const Node& n = *next++;
      scan_rate(y, n.inverse * y.head<3>() - n.shift, l, dy);
    }
  };

  double l_;
  ode::Options<ScanState> options_;
  std::vector<Node> nodes_;
  std::vector<double> steps_;
};

}  // namespace detail

/// What a scan varies.
enum class ScanParameter {
  duration,    ///< the duration of stage `stage` (s)
  momentum,    ///< l: L0 is scaled to length l (kg m^2 / s)
  shape_time,  ///< the duration of every move (s)
};

struct ScanAxis {
  ScanParameter parameter = ScanParameter::duration;
  int stage = -1;  ///< for duration: the stage's index
  std::vector<double> values;
  /// The value at which shared moves are tabulated (default: the first value). A scan cut into
  /// chunks passes the whole axis' first value, so that every chunk gives the same results.
  std::optional<double> calibration;
};

/// The results of a scan, flat: points in row-major order of the axes (point = i * n_2 + j).
struct ScanResult {
  std::size_t points = 0, stages = 0, completed = 0;
  std::vector<double> energy;       ///< L . I^-1 L / 2 at the end, in the last stage's end shape
  std::vector<double> end;          ///< L at the end, 3 per point
  std::vector<double> duration, somersaults, twists;
  /// Per stage (points x stages), when asked for: E_i, A_i, 2 E_i tau_i / l, m_i, n_i, end energy.
  std::vector<double> stage_energy, stage_area, stage_dynamic_phase, stage_somersaults, stage_twists, stage_end_energy;
  long rhs_calls = 0;   ///< right-hand side evaluations (the tabulated moves' included)
  long fallbacks = 0;   ///< points where a tabulated move missed the tolerance and was redone adaptively
};

/// Evaluate `stages` from L0 (orientation not tracked) at every point of the axes (one axis, or
/// two forming a grid), on `threads` threads (0: all cores). Rests come from the exact solution
/// (integrated where it is ill-conditioned), moves from the integrator; a move whose schedule is
/// the same at every point is tabulated once (detail::TabulatedMove), and the stages before the
/// first varied one are run once. With integrals = false the rests after the prefix give only L
/// and E (their areas and twists are not computed and count as 0: the totals of somersaults and
/// twists are then not meaningful), which is all an energy scan needs. Results do not depend on
/// the number of threads. `cancel`, when
/// set, stops the scan between points (completed tells how many points were done, in order per
/// thread block); `progress` counts finished points.
inline ScanResult scan(const Body& body, const std::vector<Stage>& stages, const Eigen::Vector3d& L0,
                       const std::vector<ScanAxis>& axes, const RunOptions& options = {}, int threads = 0,
                       bool summaries = false, bool integrals = true, const std::atomic<bool>* cancel = nullptr,
                       std::atomic<std::size_t>* progress = nullptr) {
  const char* fn = "scan";
  DIVECORE_REQUIRE(!stages.empty(), fn, "there are no stages");
  detail::require_continuous(fn, stages);
  DIVECORE_REQUIRE(axes.size() == 1 || axes.size() == 2, fn, "a scan has one or two axes");
  DIVECORE_REQUIRE(threads >= 0, fn, "threads = " + std::to_string(threads) + " is outside [1, inf) (0: all cores)");
  detail::require_finite_vector(fn, "L0", L0);
  DIVECORE_REQUIRE(L0.norm() > 0, fn, "L0 = (0, 0, 0): the momentum must be non-zero");
  for (std::size_t s = 0; s < stages.size(); ++s) {
    if (body.admits(stages[s].start_shape()) && body.admits(stages[s].end_shape())) continue;
    const std::string where = "stage " + std::to_string(s) + " ('" + stages[s].code() + "') ";
    body.require_shape(stages[s].start_shape(), fn, (where + "start shape").c_str());
    body.require_shape(stages[s].end_shape(), fn, (where + "end shape").c_str());
  }
  int first_varied = static_cast<int>(stages.size());
  bool tabulate = true;
  for (const ScanAxis& axis : axes) {
    DIVECORE_REQUIRE(!axis.values.empty(), fn, "a scan axis has no values (a scan has at least one point)");
    for (double v : axis.values) detail::require_finite(fn, "values", v);
    if (axis.parameter == ScanParameter::duration) {
      DIVECORE_REQUIRE(axis.stage >= 0 && axis.stage < static_cast<int>(stages.size()), fn,
                      "stage index " + std::to_string(axis.stage) + " is outside [0, " + std::to_string(stages.size()) + ")");
      DIVECORE_REQUIRE(stages[axis.stage].kind() != StageKind::kick, fn, "a kick has no duration to scan");
      for (double v : axis.values) detail::require_in(v >= 0, fn, "duration", v, "[0, inf)");
      first_varied = std::min(first_varied, axis.stage);
    } else {
      for (double v : axis.values) detail::require_in(v > 0, fn, "values", v, "(0, inf)");
      first_varied = 0;
      tabulate = false;  // l sets the time scale of the steps, tau_shape the schedules
    }
  }
  const std::size_t n1 = axes[0].values.size(), n2 = axes.size() == 2 ? axes[1].values.size() : 1;
  ScanResult out;
  out.points = n1 * n2;
  out.stages = stages.size();
  out.energy.assign(out.points, 0);
  out.end.assign(3 * out.points, 0);
  out.duration.assign(out.points, 0);
  out.somersaults.assign(out.points, 0);
  out.twists.assign(out.points, 0);
  if (summaries) {
    for (auto* v : {&out.stage_energy, &out.stage_area, &out.stage_dynamic_phase, &out.stage_somersaults,
                    &out.stage_twists, &out.stage_end_energy}) {
      v->assign(out.points * out.stages, 0);
    }
  }
  RunOptions run_options = options;
  run_options.exact_rigid = true;
  const Eigen::Vector4d identity(1, 0, 0, 0);

  // The point's stage list (or, with point = npos, the calibration point's).
  const std::size_t npos = static_cast<std::size_t>(-1);
  const auto configure = [&](std::vector<Stage>& list, Eigen::Vector3d& start, std::size_t point) {
    start = L0;
    const std::size_t index[2] = {point / n2, point % n2};
    for (std::size_t a = 0; a < axes.size(); ++a) {
      const double v = point == npos ? axes[a].calibration.value_or(axes[a].values.front()) : axes[a].values[index[a]];
      switch (axes[a].parameter) {
        case ScanParameter::duration: list[axes[a].stage] = stages[axes[a].stage].with_duration(v); break;
        case ScanParameter::momentum: start = L0 * (v / L0.norm()); break;
        case ScanParameter::shape_time:
          for (std::size_t s = 0; s < list.size(); ++s) {
            if (stages[s].kind() == StageKind::move) list[s] = list[s].with_duration(v);
          }
          break;
      }
    }
  };

  // The common prefix, run once.
  Eigen::Vector3d prefix_end = L0;
  double prefix_duration = 0, prefix_somersaults = 0, prefix_twists = 0;
  std::vector<StageSummary> prefix;
  for (int s = 0; s < first_varied; ++s) {
    prefix.push_back(run_stage(body, stages[s], prefix_end, identity, run_options));
    prefix_end = prefix.back().end;
    prefix_duration += prefix.back().duration;
    prefix_somersaults += prefix.back().somersaults;
    prefix_twists += prefix.back().twists;
    out.rhs_calls += prefix.back().rhs_calls;
  }

  // Tabulate the moves after the prefix that every point shares, calibrated on one point.
  std::vector<std::unique_ptr<detail::TabulatedMove>> tables(stages.size());
  if (tabulate) {
    std::vector<Stage> list = stages;
    Eigen::Vector3d start;
    configure(list, start, npos);
    Eigen::Vector3d L = prefix_end;
    for (std::size_t s = first_varied; s < list.size(); ++s) {
      bool varied = false;
      for (const ScanAxis& axis : axes) varied |= axis.stage == static_cast<int>(s);
      if (list[s].kind() == StageKind::move && !varied) {
        ScanState y = ScanState::Zero();
        y.head<3>() = L;
        tables[s] = std::make_unique<detail::TabulatedMove>(body, list[s], y, run_options);
      }
      L = run_stage(body, list[s], L, identity, run_options).end;
    }
  }

  // Shape-only work, once: the inertia at each stage's start (rests) and end (energies).
  std::vector<Eigen::Matrix3d> start_inertia(stages.size()), end_inverse(stages.size());
  for (std::size_t s = 0; s < stages.size(); ++s) {
    start_inertia[s] = body.inertia(stages[s].start_shape());
    end_inverse[s] = body.inertia(stages[s].end_shape()).inverse();
  }
  const auto end_energy = [&](std::size_t s, const Eigen::Vector3d& L) { return 0.5 * L.dot(end_inverse[s] * L); };

  const auto evaluate = [&](std::vector<Stage>& list, std::size_t point, long& rhs_calls, long& fallbacks) {
    Eigen::Vector3d start;
    configure(list, start, point);
    Eigen::Vector3d L = first_varied > 0 ? prefix_end : start;
    double duration = prefix_duration, somersaults = prefix_somersaults, twists = prefix_twists;
    for (std::size_t s = 0; s < static_cast<std::size_t>(first_varied) && summaries; ++s) {
      const std::size_t at = point * out.stages + s;
      out.stage_energy[at] = prefix[s].energy;
      out.stage_area[at] = prefix[s].area;
      out.stage_dynamic_phase[at] = prefix[s].dynamic_phase;
      out.stage_somersaults[at] = prefix[s].somersaults;
      out.stage_twists[at] = prefix[s].twists;
      out.stage_end_energy[at] = prefix[s].end_energy;
    }
    for (std::size_t s = first_varied; s < list.size(); ++s) {
      StageSummary summary;
      ScanState y = ScanState::Zero();
      y.head<3>() = L;
      long calls = 0;
      if (!integrals && list[s].kind() == StageKind::rest) {
        const RigidOrbit orbit(start_inertia[s], L);
        summary.duration = list[s].duration();
        summary.end = orbit(summary.duration);
        summary.energy = orbit.energy();
        summary.dynamic_phase = 2 * orbit.energy() * summary.duration / L.norm();
        summary.end_energy = orbit.energy();
      } else if (tables[s] && tables[s]->run(y, calls)) {
        const double l = L.norm();
        summary.duration = list[s].duration();
        summary.end = y.head<3>();
        summary.dynamic_phase = y[3] / l;
        summary.energy = y[3] / (2 * summary.duration);
        summary.area = y[4];
        summary.twists = y[5] / detail::two_pi;
        summary.somersaults = (summary.dynamic_phase - summary.area / (l * l)) / detail::two_pi;
        summary.end_energy = end_energy(s, summary.end);
        summary.rhs_calls = calls;
      } else {
        fallbacks += tables[s] ? 1 : 0;
        summary = run_stage(body, list[s], L, identity, run_options);
      }
      rhs_calls += summary.rhs_calls;
      L = summary.end;
      duration += summary.duration;
      somersaults += summary.somersaults;
      twists += summary.twists;
      if (summaries) {
        const std::size_t at = point * out.stages + s;
        out.stage_energy[at] = summary.energy;
        out.stage_area[at] = summary.area;
        out.stage_dynamic_phase[at] = summary.dynamic_phase;
        out.stage_somersaults[at] = summary.somersaults;
        out.stage_twists[at] = summary.twists;
        out.stage_end_energy[at] = summary.end_energy;
      }
    }
    out.energy[point] = end_energy(list.size() - 1, L);
    for (int k = 0; k < 3; ++k) out.end[3 * point + k] = L[k];
    out.duration[point] = duration;
    out.somersaults[point] = somersaults;
    out.twists[point] = twists;
  };

  const int workers = std::max(1, std::min<int>(threads > 0 ? threads : static_cast<int>(std::thread::hardware_concurrency()),
                                               static_cast<int>(out.points)));
  std::vector<long> calls(workers, 0), fallbacks(workers, 0);
  std::vector<std::size_t> done(workers, 0);
  std::vector<std::exception_ptr> errors(workers);
  const auto work = [&](int w) {
    try {
      std::vector<Stage> list = stages;
      const std::size_t begin = out.points * w / workers, end = out.points * (w + 1) / workers;
      for (std::size_t p = begin; p < end; ++p) {
        if (cancel && cancel->load(std::memory_order_relaxed)) break;
        evaluate(list, p, calls[w], fallbacks[w]);
        ++done[w];
        if (progress) progress->fetch_add(1, std::memory_order_relaxed);
      }
    } catch (...) {
      errors[w] = std::current_exception();
    }
  };
  if (workers == 1) {
    work(0);
  } else {
    std::vector<std::thread> pool;
    for (int w = 0; w < workers; ++w) pool.emplace_back(work, w);
    for (auto& t : pool) t.join();
  }
  for (const auto& e : errors) {
    if (e) std::rethrow_exception(e);
  }
  for (int w = 0; w < workers; ++w) {
    out.rhs_calls += calls[w];
    out.fallbacks += fallbacks[w];
    out.completed += done[w];
  }
  return out;
}

}  // namespace divecore
