// Shape-changing dynamics: stages against the exact rigid solution, conservation, Cabrera's phase
// formula against the integrated orientation, kicks as the limit of fast moves, the scaling law and
// time reversal.
#include <divecore/divecore.hpp>

#include <random>

#include "check.hpp"

using divecore::Body;
using divecore::RunOptions;
using divecore::Stage;
using divecore::StageSummary;
using Eigen::Vector3d;
using Eigen::Vector4d;

namespace {

constexpr double pi = 3.14159265358979323846;

double wrap(double a) { return std::remainder(a, 2 * pi); }

/// The 513XD-like sequence of sec:513XD with made-up rest times.
std::vector<Stage> nine_stages(double shape_time, double scale = 1) {
  return {Stage::rest("UU", 0.2 * scale),          Stage::move("LU", shape_time), Stage::rest("DU", 0.02 * scale),
          Stage::move("HL", shape_time),            Stage::rest("UD", 0.3 * scale), Stage::move("LH", shape_time),
          Stage::rest("DU", 0.02 * scale),          Stage::move("HU", shape_time), Stage::rest("UU", 0.2 * scale)};
}

std::vector<Stage> random_stages(std::mt19937& rng, int count) {
  const char* rests[] = {"UU", "DU", "UD", "DD"};
  std::uniform_real_distribution<double> time(0.01, 0.3);
  std::vector<Stage> stages;
  std::string shape = "UU";
  for (int k = 0; k < count; ++k) {
    if (k % 2 == 0) {
      stages.push_back(Stage::rest(shape, time(rng)));
    } else {
      std::string next = rests[rng() % 4];
      if (next == shape) next = shape == "UU" ? "DU" : "UU";
      std::string code;
      for (int a = 0; a < 2; ++a) code += shape[a] == next[a] ? shape[a] : (next[a] == 'U' ? 'H' : 'L');
      stages.push_back(Stage::move(code, time(rng)));
      shape = next;
    }
  }
  return stages;
}

}  // namespace

int main() {
  const Body body = Body::frohlich();
  const double l = 100;
  const Vector3d somersault(0, l, 0);
  const Vector4d identity(1, 0, 0, 0);
  RunOptions tight;
  tight.rtol = 1e-12;
  tight.atol = 1e-12;

  // A rest integrated against the exact orbit (eq:Lorbit), and both paths of run_stage agree.
  {
    const Vector3d l3 = divecore::rotation_x(-0.147) * somersault;
    const Stage rest = Stage::rest("DU", 1.0);
    const StageSummary numeric = divecore::run_stage(body, rest, l3, identity, tight);
    RunOptions exact = tight;
    exact.exact_rigid = true;
    const StageSummary analytic = divecore::run_stage(body, rest, l3, identity, exact);
    const divecore::RigidOrbit orbit(body.inertia(rest.start_shape()), l3);
    CHECK((numeric.end - orbit(1.0)).norm() < 1e-10 * l);
    CHECK((analytic.end - orbit(1.0)).norm() < 1e-13 * l);
    CHECK_CLOSE(numeric.energy, orbit.energy(), 1e-11);
    // Energy conserved at rest, to the accumulated integration error over three periods.
    CHECK(std::abs(numeric.end_energy / numeric.start_energy - 1) < 1e-10);
    CHECK_CLOSE(numeric.dynamic_phase, analytic.dynamic_phase, 1e-10);
    CHECK_CLOSE(numeric.area, analytic.area, 1e-10);
    CHECK_CLOSE(numeric.twists, analytic.twists, 1e-10);
    CHECK_CLOSE(numeric.somersaults, analytic.somersaults, 1e-10);
    CHECK((numeric.end_orientation - analytic.end_orientation).norm() < 1e-9);
    CHECK(analytic.rhs_calls == 0 && numeric.rhs_calls > 0);
    // About three periods of twist in one second (T_3 = 0.339 s).
    CHECK(std::abs(numeric.twists - 1.0 / orbit.period()) < 0.5);
  }

  // |L| conserved on a move; Cabrera's somersault (eq:cab, phases and areas summed) equals the
  // somersault read off the integrated orientation, stage by stage.
  RunOptions tightest;
  tightest.rtol = 1e-13;
  tightest.atol = 1e-13;
  std::mt19937 rng(5);
  for (int trial = 0; trial < 4; ++trial) {
    const std::vector<Stage> stages = trial == 0 ? nine_stages(0.25) : random_stages(rng, 9);
    const Vector3d L0 = trial < 2 ? somersault : Vector3d(10, 90, -20).normalized() * l;
    Vector3d L = L0;
    Vector4d q = divecore::aligned_orientation(L0);  // spatial l along e_y, somersault angle 0
    double cabrera = 0;
    for (const Stage& stage : stages) {
      const StageSummary s = divecore::run_stage(body, stage, L, q, tightest);
      const double drift = s.end.norm() / s.start.norm() - 1;
      divecore::test::check(std::abs(drift) < 1e-12, "|L| conserved on " + s.code + ": " + divecore::test::show(drift),
                            __FILE__, __LINE__);
      cabrera += 2 * pi * s.somersaults;
      L = s.end;
      q = s.end_orientation;
      const Vector3d spatial = divecore::rotation_of(q) * L;
      CHECK((spatial - Vector3d(0, l, 0)).norm() < 1e-9 * l);  // l = R L stays fixed
      const double orientation = divecore::somersault_angle(q, L);
      divecore::test::check(std::abs(wrap(orientation - cabrera)) < 1e-8,
                            "Cabrera vs orientation after " + s.code + ": " + divecore::test::show(wrap(orientation - cabrera)),
                            __FILE__, __LINE__);
    }
  }

  // A realistic move with tau_shape -> 0 converges to the kick (eq:Lkick): L, energy and phases.
  {
    const Vector3d start = divecore::RigidOrbit(body.inertia(divecore::arm_path("DU").from), divecore::rotation_x(-0.147) * somersault)(0.17);
    const StageSummary kick = divecore::run_stage(body, Stage::kick("HL"), start, identity, tight);
    double previous = 1e300;
    for (double tau : {1e-3, 1e-4, 1e-5, 1e-6}) {
      const StageSummary move = divecore::run_stage(body, Stage::move("HL", tau), start, identity, tight);
      const double error = (move.end - kick.end).norm() / l;
      CHECK(error < previous / 5);  // first order in tau
      previous = error;
      // L turns at about l / J_z ~ 100 rad/s while the arms move: the error is about 17 l tau.
      if (tau == 1e-6) {
        CHECK(error < 1e-4);
        CHECK(std::abs(move.end_energy / kick.end_energy - 1) < 1e-5);
        CHECK(std::abs(move.dynamic_phase - kick.dynamic_phase) < 1e-4);
        CHECK(std::abs(move.area - kick.area) / (l * l) < 1e-4);
        CHECK(std::abs(move.twists - kick.twists) < 1e-4);
        CHECK((move.end_orientation - kick.end_orientation).norm() < 1e-4);
      }
    }
  }

  // The scaling law (docs/conventions.md): (l, tau_shape) and (2 l, tau_shape / 2) give the same dive in
  // scaled time: times x l, energies / l^2 and areas / l^2 agree.
  {
    const divecore::SequenceSummary a = divecore::run_sequence(body, nine_stages(0.25, 1.0), somersault, identity, tight);
    const divecore::SequenceSummary b = divecore::run_sequence(body, nine_stages(0.125, 0.5), 2 * somersault, identity, tight);
    for (std::size_t i = 0; i < a.stages.size(); ++i) {
      CHECK_CLOSE(a.stages[i].energy / (l * l), b.stages[i].energy / (4 * l * l), 1e-9);
      CHECK_CLOSE(a.stages[i].area / (l * l), b.stages[i].area / (4 * l * l), 1e-9);
      CHECK_CLOSE(a.stages[i].dynamic_phase, b.stages[i].dynamic_phase, 1e-9);
      CHECK_CLOSE(a.stages[i].somersaults, b.stages[i].somersaults, 1e-9);
      CHECK_CLOSE(a.stages[i].twists, b.stages[i].twists, 1e-9);
    }
    CHECK((a.end / l - b.end / (2 * l)).norm() < 1e-9);
  }

  // Time reversal: L~(t) = -L(-t) solves eq:eom with the reversed schedule, so the reversed
  // sequence from -L(end) returns to -L(0).
  {
    const std::vector<Stage> forward = random_stages(rng, 7);
    const Vector3d L0 = Vector3d(5, 95, -15).normalized() * l;
    const divecore::SequenceSummary go = divecore::run_sequence(body, forward, L0, identity, tight);
    std::vector<Stage> backward;
    for (auto it = forward.rbegin(); it != forward.rend(); ++it) backward.push_back(it->reversed());
    const divecore::SequenceSummary back = divecore::run_sequence(body, backward, -go.end, identity, tight);
    CHECK((back.end + L0).norm() < 1e-9 * l);
    CHECK_CLOSE(back.somersaults, go.somersaults, 1e-8);
    CHECK_CLOSE(back.twists, -go.twists, 1e-8);  // the longitude of -L(-t) winds the other way
  }

  // The dense trajectory agrees with the stage ends.
  {
    const std::vector<Stage> stages = nine_stages(0.25);
    const divecore::SequenceSummary run = divecore::run_sequence(body, stages, somersault, identity);
    std::vector<double> times;
    for (int k = 0; k <= 100; ++k) times.push_back(run.duration * k / 100);
    const divecore::Trajectory path = divecore::sample_sequence(body, stages, somersault, identity, times);
    CHECK(path.time.size() == times.size());
    CHECK((path.momentum.back() - run.end).norm() < 1e-9 * l);
    CHECK(path.stage.front() == 0 && path.stage.back() == 8);
    for (std::size_t k = 0; k < times.size(); ++k) CHECK(std::abs(path.momentum[k].norm() - l) < 1e-8 * l);
    // The running integrals start at 0 and end at the run's totals.
    CHECK(path.dynamic_phase.front() == 0 && path.area.front() == 0 && path.twists.front() == 0);
    CHECK_CLOSE(path.dynamic_phase.back(), run.dynamic_phase, 1e-12);
    CHECK_CLOSE(path.area.back(), run.area, 1e-12);
    CHECK_CLOSE(path.twists.back(), run.twists, 1e-12);
    CHECK_CLOSE(path.somersaults.back(), run.somersaults, 1e-12);
    for (std::size_t k = 0; k < times.size(); ++k) {
      const double phi = divecore::somersault_angle(path.orientation[k], path.momentum[k]);
      CHECK(std::abs(std::remainder(phi - divecore::two_pi * path.somersaults[k], divecore::two_pi)) < 1e-8);
    }
  }

  // Preconditions.
  CHECK_THROWS(Stage::rest("UU", -1), std::domain_error);
  CHECK_THROWS(Stage::move("UU", 0.25), std::invalid_argument);
  CHECK_THROWS(Stage::move("HL", 0), std::domain_error);
  CHECK_THROWS(divecore::run_stage(body, Stage::rest("UU", 1), Vector3d::Zero(), identity), std::invalid_argument);
  RunOptions bad;
  bad.rtol = 0;
  CHECK_THROWS(divecore::run_stage(body, Stage::rest("UU", 1), somersault, identity, bad), std::domain_error);
  return divecore::test::report("test_dynamics");
}
