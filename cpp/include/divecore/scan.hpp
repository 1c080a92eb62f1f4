/// @file scan.hpp Scans: a stage sequence evaluated over arrays or grids of stage times, l or tau_shape, on all cores.
#pragma once

#include <Eigen/Core>
#include <Eigen/LU>
#include <algorithm>
#include <atomic>
#include <cmath>
#include <exception>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "body.hpp"
#include "constants.hpp"
#include "dynamics.hpp"
#include "precondition.hpp"
#include "rigid_orbit.hpp"
#include "stage.hpp"
#include "tabulated_move.hpp"

namespace divecore {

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

namespace detail {

/// What the arguments of a scan fix before any point runs.
struct ScanPlan {
  int first_varied = 0;  ///< the first stage an axis changes: stages before it are the same at every point
  bool tabulate = true;  ///< whether shared moves can be tabulated (false with an l or tau_shape axis)
  std::size_t n1 = 0, n2 = 1;  ///< values per axis (n2 = 1 for one axis); points = n1 * n2
};

/// Check a scan's arguments (std::invalid_argument when malformed or non-finite, std::domain_error
/// when out of range) and plan it.
inline ScanPlan validate_scan(const char* fn, const Body& body, const std::vector<Stage>& stages, const Eigen::Vector3d& L0,
                              const std::vector<ScanAxis>& axes, int threads) {
  DIVECORE_REQUIRE(!stages.empty(), fn, "there are no stages");
  require_continuous(fn, stages);
  DIVECORE_REQUIRE(axes.size() == 1 || axes.size() == 2, fn, "a scan has one or two axes");
  DIVECORE_REQUIRE_IN(threads >= 0, fn, "threads = " + std::to_string(threads) + " is outside [1, inf) (0: all cores)");
  require_momentum(fn, "L0", L0);
  DIVECORE_REQUIRE(L0.norm() > 0, fn, "L0 = (0, 0, 0): the momentum must be non-zero");
  for (std::size_t s = 0; s < stages.size(); ++s) {
    if (body.admits(stages[s].start_shape()) && body.admits(stages[s].end_shape())) continue;
    const std::string where = "stage " + std::to_string(s) + " ('" + stages[s].code() + "') ";
    body.require_shape(stages[s].start_shape(), fn, (where + "start shape").c_str());
    body.require_shape(stages[s].end_shape(), fn, (where + "end shape").c_str());
  }
  ScanPlan plan;
  plan.first_varied = static_cast<int>(stages.size());
  for (const ScanAxis& axis : axes) {
    DIVECORE_REQUIRE(!axis.values.empty(), fn, "a scan axis has no values (a scan has at least one point)");
    for (double v : axis.values) require_finite(fn, "values", v);
    if (axis.parameter == ScanParameter::duration) {
      DIVECORE_REQUIRE_IN(axis.stage >= 0 && axis.stage < static_cast<int>(stages.size()), fn,
                          "stage index " + std::to_string(axis.stage) + " is outside [0, " + std::to_string(stages.size()) + ")");
      DIVECORE_REQUIRE(stages[axis.stage].kind() != StageKind::kick, fn, "a kick has no duration to scan");
      for (double v : axis.values) require_in(v >= 0, fn, "duration", v, "[0, inf)");
      plan.first_varied = std::min(plan.first_varied, axis.stage);
    } else {
      for (double v : axis.values) require_in(v > 0, fn, "values", v, "(0, inf)");
      if (axis.parameter == ScanParameter::momentum) {
        for (double v : axis.values) require_in(v <= kMaxMomentum, fn, "l", v, "(0, 1e150] (l^2 would overflow)");
      }
      plan.first_varied = 0;
      plan.tabulate = false;  // l sets the time scale of the steps, tau_shape the schedules
    }
  }
  plan.n1 = axes[0].values.size();
  plan.n2 = axes.size() == 2 ? axes[1].values.size() : 1;
  return plan;
}

/// The calibration point of configure_point: every axis at its calibration value.
inline constexpr std::size_t kCalibrationPoint = static_cast<std::size_t>(-1);

/// Set `list` (a copy of `stages`) and the start L to those of `point` (point = i * n2 + j), or
/// with kCalibrationPoint to the calibration values.
inline void configure_point(const std::vector<Stage>& stages, const Eigen::Vector3d& L0, const std::vector<ScanAxis>& axes,
                            std::size_t n2, std::size_t point, std::vector<Stage>& list, Eigen::Vector3d& start) {
  start = L0;
  const std::size_t index[2] = {point / n2, point % n2};
  for (std::size_t a = 0; a < axes.size(); ++a) {
    const double v =
        point == kCalibrationPoint ? axes[a].calibration.value_or(axes[a].values.front()) : axes[a].values[index[a]];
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
}

/// The stages before the first varied one, run once from L0 (they are the same at every point).
struct ScanPrefix {
  std::vector<StageSummary> stages;
  Eigen::Vector3d end = Eigen::Vector3d::Zero();  ///< L where the varied stages start
  double duration = 0, somersaults = 0, twists = 0;
  long rhs_calls = 0;
};

inline ScanPrefix run_prefix(const Body& body, const std::vector<Stage>& stages, const Eigen::Vector3d& L0, int first_varied,
                             const RunOptions& options) {
  ScanPrefix prefix;
  prefix.end = L0;
  for (int s = 0; s < first_varied; ++s) {
    prefix.stages.push_back(run_stage(body, stages[s], prefix.end, Eigen::Vector4d(1, 0, 0, 0), options));
    const StageSummary& done = prefix.stages.back();
    prefix.end = done.end;
    prefix.duration += done.duration;
    prefix.somersaults += done.somersaults;
    prefix.twists += done.twists;
    prefix.rhs_calls += done.rhs_calls;
  }
  return prefix;
}

/// The tables of the moves after the prefix that no axis varies (null elsewhere), calibrated on
/// the calibration point from the prefix's end. Precondition: plan.tabulate.
inline std::vector<std::unique_ptr<TabulatedMove>> tabulate_shared_moves(
    const Body& body, const std::vector<Stage>& stages, const std::vector<ScanAxis>& axes, const Eigen::Vector3d& L0,
    const ScanPlan& plan, const Eigen::Vector3d& prefix_end, const RunOptions& options) {
  std::vector<std::unique_ptr<TabulatedMove>> tables(stages.size());
  std::vector<Stage> list = stages;
  Eigen::Vector3d start;
  configure_point(stages, L0, axes, plan.n2, kCalibrationPoint, list, start);
  Eigen::Vector3d L = prefix_end;
  for (std::size_t s = plan.first_varied; s < list.size(); ++s) {
    bool varied = false;
    for (const ScanAxis& axis : axes) varied |= axis.stage == static_cast<int>(s);
    if (list[s].kind() == StageKind::move && !varied) {
      ScanState y = ScanState::Zero();
      y.head<3>() = L;
      tables[s] = std::make_unique<TabulatedMove>(body, list[s], y, options);
    }
    L = run_stage(body, list[s], L, Eigen::Vector4d(1, 0, 0, 0), options).end;
  }
  return tables;
}

/// Write stage s's columns of `summary` into the per-stage arrays of point `point`.
inline void store_stage(ScanResult& out, std::size_t point, std::size_t s, const StageSummary& summary) {
  const std::size_t at = point * out.stages + s;
  out.stage_energy[at] = summary.energy;
  out.stage_area[at] = summary.area;
  out.stage_dynamic_phase[at] = summary.dynamic_phase;
  out.stage_somersaults[at] = summary.somersaults;
  out.stage_twists[at] = summary.twists;
  out.stage_end_energy[at] = summary.end_energy;
}

/// One point of a scan: its stages after the prefix, each a rest from the exact solution, a
/// tabulated move, or run_stage. Shared read-only between threads; each point writes only its
/// own entries of the result, so points may run in any order and on any thread.
class ScanPoint {
 public:
  ScanPoint(const Body& body, const std::vector<Stage>& stages, const Eigen::Vector3d& L0, const std::vector<ScanAxis>& axes,
            const ScanPlan& plan, const ScanPrefix& prefix, const std::vector<std::unique_ptr<TabulatedMove>>& tables,
            const RunOptions& options, bool summaries, bool integrals)
      : body_(body), stages_(stages), L0_(L0), axes_(axes), plan_(plan), prefix_(prefix), tables_(tables),
        options_(options), summaries_(summaries), integrals_(integrals),
        start_inertia_(stages.size()), end_inverse_(stages.size()) {
    // Shape-only work, once: the inertia at each stage's start (rests) and end (energies).
    for (std::size_t s = 0; s < stages.size(); ++s) {
      start_inertia_[s] = body.inertia(stages[s].start_shape());
      end_inverse_[s] = body.inertia(stages[s].end_shape()).inverse();
    }
  }

  /// Evaluate point `point` into `out`, with `list` as scratch (a copy of the stages).
  void operator()(std::vector<Stage>& list, std::size_t point, ScanResult& out, long& rhs_calls, long& fallbacks) const {
    Eigen::Vector3d start;
    configure_point(stages_, L0_, axes_, plan_.n2, point, list, start);
    Eigen::Vector3d L = plan_.first_varied > 0 ? prefix_.end : start;
    double duration = prefix_.duration, somersaults = prefix_.somersaults, twists = prefix_.twists;
    for (std::size_t s = 0; s < static_cast<std::size_t>(plan_.first_varied) && summaries_; ++s) {
      store_stage(out, point, s, prefix_.stages[s]);
    }
    for (std::size_t s = plan_.first_varied; s < list.size(); ++s) {
      const StageSummary summary = stage(list[s], s, L, fallbacks);
      rhs_calls += summary.rhs_calls;
      L = summary.end;
      duration += summary.duration;
      somersaults += summary.somersaults;
      twists += summary.twists;
      if (summaries_) store_stage(out, point, s, summary);
    }
    out.energy[point] = end_energy(list.size() - 1, L);
    for (int k = 0; k < 3; ++k) out.end[3 * point + k] = L[k];
    out.duration[point] = duration;
    out.somersaults[point] = somersaults;
    out.twists[point] = twists;
  }

 private:
  double end_energy(std::size_t s, const Eigen::Vector3d& L) const { return 0.5 * L.dot(end_inverse_[s] * L); }

  /// Stage s (= `stage`, as configured for the point) from L.
  StageSummary stage(const Stage& stage, std::size_t s, const Eigen::Vector3d& L, long& fallbacks) const {
    StageSummary summary;
    ScanState y = ScanState::Zero();
    y.head<3>() = L;
    long calls = 0;
    if (!integrals_ && stage.kind() == StageKind::rest) {
      // Energy only: L and E from the exact solution (eq:conserveE), 2 E tau / l; no area, no winding.
      const RigidOrbit orbit(start_inertia_[s], L);
      summary.duration = stage.duration();
      summary.end = orbit(summary.duration);
      summary.energy = orbit.energy();
      summary.dynamic_phase = 2 * orbit.energy() * summary.duration / L.norm();
      summary.end_energy = orbit.energy();
    } else if (tables_[s] && tables_[s]->run(y, calls)) {
      const double l = L.norm();
      summary.duration = stage.duration();
      summary.end = y.head<3>();
      summary.dynamic_phase = y[3] / l;
      summary.energy = y[3] / (2 * summary.duration);
      summary.area = y[4];
      summary.twists = y[5] / two_pi;
      summary.somersaults = (summary.dynamic_phase - summary.area / (l * l)) / two_pi;  // eq:cab
      summary.end_energy = end_energy(s, summary.end);
      summary.rhs_calls = calls;
    } else {
      fallbacks += tables_[s] ? 1 : 0;
      summary = run_stage(body_, stage, L, Eigen::Vector4d(1, 0, 0, 0), options_);
    }
    return summary;
  }

  const Body& body_;
  const std::vector<Stage>& stages_;
  const Eigen::Vector3d& L0_;
  const std::vector<ScanAxis>& axes_;
  const ScanPlan& plan_;
  const ScanPrefix& prefix_;
  const std::vector<std::unique_ptr<TabulatedMove>>& tables_;
  const RunOptions& options_;
  bool summaries_, integrals_;
  std::vector<Eigen::Matrix3d> start_inertia_, end_inverse_;
};

/// What the workers of run_parallel did, summed.
struct ParallelTally {
  long rhs_calls = 0, fallbacks = 0;
  std::size_t completed = 0;
};

/// Run points 0..points-1 on `threads` threads (0: all cores; never more than points), each
/// thread a contiguous block in order: `make_worker()` gives each thread its callable
/// worker(point, rhs_calls, fallbacks). `cancel`, when set, stops every thread before its next
/// point; `progress` counts finished points. The first exception of a thread is rethrown after
/// all have joined. A thread that cannot be started (the system's limit on threads or memory)
/// stops the others before their next point; once those that started have joined, it is a
/// std::runtime_error naming how many started. Invariant: which thread runs a point does not
/// change its result.
template <class MakeWorker>
ParallelTally run_parallel(std::size_t points, int threads, const std::atomic<bool>* cancel,
                           std::atomic<std::size_t>* progress, const MakeWorker& make_worker) {
  const int workers = std::max(1, std::min<int>(threads > 0 ? threads : static_cast<int>(std::thread::hardware_concurrency()),
                                               static_cast<int>(std::min<std::size_t>(points, 1u << 30))));
  std::vector<long> calls(workers, 0), fallbacks(workers, 0);
  std::vector<std::size_t> done(workers, 0);
  std::vector<std::exception_ptr> errors(workers);
  std::atomic<bool> abandon{false};  // set when a thread could not be started
  const auto work = [&](int w) {
    try {
      auto worker = make_worker();
      const std::size_t begin = points * w / workers, end = points * (w + 1) / workers;
      for (std::size_t p = begin; p < end; ++p) {
        if (abandon.load(std::memory_order_relaxed) || (cancel && cancel->load(std::memory_order_relaxed))) break;
        worker(p, calls[w], fallbacks[w]);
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
    pool.reserve(workers);
    std::string failure;
    for (int w = 0; w < workers; ++w) {
      try {
        pool.emplace_back(work, w);
      } catch (const std::exception& e) {  // std::system_error (EAGAIN), or std::bad_alloc
        abandon = true;
        failure = e.what();
        break;
      }
    }
    for (auto& t : pool) t.join();
    if (abandon) {
      throw std::runtime_error("scan: could not start thread " + std::to_string(pool.size() + 1) + " of " +
                               std::to_string(workers) + " (" + failure + "); the " + std::to_string(pool.size()) +
                               " started were stopped and joined: use fewer threads");
    }
  }
  for (const auto& e : errors) {
    if (e) std::rethrow_exception(e);
  }
  ParallelTally tally;
  for (int w = 0; w < workers; ++w) {
    tally.rhs_calls += calls[w];
    tally.fallbacks += fallbacks[w];
    tally.completed += done[w];
  }
  return tally;
}

}  // namespace detail

/// Evaluate `stages` from L0 (orientation not tracked) at every point of the axes (one axis, or
/// two forming a grid), on `threads` threads (0: all cores). Rests come from the exact solution
/// (integrated where it is ill-conditioned), moves from the integrator; a move whose schedule is
/// the same at every point is tabulated once (detail::TabulatedMove), and the stages before the
/// first varied one are run once. With integrals = false the rests after the prefix give only L
/// and E (their areas and twists are not computed and count as 0: the totals of somersaults and
/// twists are then not meaningful), which is all an energy scan needs. Results do not depend on
/// the number of threads. `cancel`, when set, stops the scan between points (completed tells how
/// many points were done, in order per thread block); `progress` counts finished points.
inline ScanResult scan(const Body& body, const std::vector<Stage>& stages, const Eigen::Vector3d& L0,
                       const std::vector<ScanAxis>& axes, const RunOptions& options = {}, int threads = 0,
                       bool summaries = false, bool integrals = true, const std::atomic<bool>* cancel = nullptr,
                       std::atomic<std::size_t>* progress = nullptr) {
  const detail::ScanPlan plan = detail::validate_scan("scan", body, stages, L0, axes, threads);
  ScanResult out;
  out.points = plan.n1 * plan.n2;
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

  const detail::ScanPrefix prefix = detail::run_prefix(body, stages, L0, plan.first_varied, run_options);
  out.rhs_calls += prefix.rhs_calls;
  std::vector<std::unique_ptr<detail::TabulatedMove>> tables(stages.size());
  if (plan.tabulate) tables = detail::tabulate_shared_moves(body, stages, axes, L0, plan, prefix.end, run_options);
  const detail::ScanPoint evaluate(body, stages, L0, axes, plan, prefix, tables, run_options, summaries, integrals);

  const detail::ParallelTally tally = detail::run_parallel(out.points, threads, cancel, progress, [&] {
    return [&evaluate, &out, list = stages](std::size_t point, long& calls, long& fallbacks) mutable {
      evaluate(list, point, out, calls, fallbacks);
    };
  });
  out.rhs_calls += tally.rhs_calls;
  out.fallbacks += tally.fallbacks;
  out.completed += tally.completed;
  return out;
}

}  // namespace divecore
