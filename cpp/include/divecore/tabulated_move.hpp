/// @file tabulated_move.hpp A move shared by many starts, integrated on a tabulated grid of I^-1 and I^-1 A.
#pragma once

#include <Eigen/Core>
#include <Eigen/LU>
#include <string>
#include <utility>
#include <vector>

#include "body.hpp"
#include "dynamics.hpp"
#include "ode_control.hpp"
#include "ode_integrate.hpp"
#include "ode_stepper.hpp"
#include "precondition.hpp"
#include "stage.hpp"

namespace divecore {

/// The state integrated through a tabulated move: L, int Omega . L dt, the area and the winding
/// (MotionState without the orientation).
using ScanState = Eigen::Matrix<double, 6, 1>;

namespace detail {

/// d/dt of a ScanState given Omega: dL/dt = L x Omega (eq:eom), Omega . L (eq:cab), the area rate
/// -l L_z dlambda/dt and dlambda/dt (the area and its gauge: see the README).
inline void scan_rate(const ScanState& y, const Eigen::Vector3d& omega, double l, ScanState& dy) {
  const Eigen::Vector3d L = y.head<3>();
  const Eigen::Vector3d Ldot = L.cross(omega);
  dy.head<3>() = Ldot;
  dy[3] = omega.dot(L);
  const double lambda_dot = longitude_rate(L, Ldot);
  dy[4] = -l * L.z() * lambda_dot;
  dy[5] = lambda_dot;
}

/// The tolerances of RunOptions for a ScanState, scaled like integration_options, times `factor`.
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

/// A move whose shape schedule is the same for every start: the Dormand-Prince steps of a
/// calibration run (at a quarter of the tolerance) are kept, with M = I^-1 and w = I^-1 A at
/// every stage node, so that a start costs two 3x3 products per right-hand side and no body model
/// (Omega = M L - w, eq:eom).
/// Invariant: the grid and the nodes do not depend on the start integrated, so results are
/// reproducible whatever the order of the starts. run() checks each step's embedded error
/// estimate against the tolerance and reports failure, so the caller can fall back to the
/// adaptive integration (run_stage).
class TabulatedMove {
 public:
  /// Precondition: `move` a move of `body`; the calibration state finite with |L| > 0.
  /// Throws IntegrationError if the calibration run fails.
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

  /// Integrate y through the move on the fixed grid; false if some step misses the tolerance
  /// (y is then partly advanced and rhs_calls unchanged).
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

}  // namespace divecore
