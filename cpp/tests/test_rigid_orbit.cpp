// The rigid body's exact solution (sec:eqsystem) against a numerical integration of eq:eom, its
// period eq:T against the return time, and the solid angle eq:S against a numerical area integral.
#include <divecore/divecore.hpp>

#include <random>

#include "check.hpp"

using divecore::RigidOrbit;
using Eigen::Matrix3d;
using Eigen::Vector3d;

namespace {

constexpr double pi = 3.14159265358979323846;

/// dL/dt = L x I^-1 L (eq:eom, A = 0) by classical RK4 at n and 2n steps, Richardson-extrapolated.
Vector3d integrate(const Matrix3d& inertia, const Vector3d& start, double t, int n) {
  const Matrix3d inverse = inertia.inverse();
  const auto f = [&](const Vector3d& L) -> Vector3d { return L.cross(inverse * L); };
  const auto rk4 = [&](int steps) {
    Vector3d L = start;
    const double h = t / steps;
    for (int k = 0; k < steps; ++k) {
      const Vector3d k1 = f(L), k2 = f(L + h / 2 * k1), k3 = f(L + h / 2 * k2), k4 = f(L + h * k3);
      L += h / 6 * (k1 + 2 * k2 + 2 * k3 + k4);
    }
    return L;
  };
  return (16 * rk4(2 * n) - rk4(n)) / 15;
}

/// A / l^2 = -(1/l) int z d(longitude) over one period, in the principal frame, by the trapezoidal
/// rule on the periodic integrand (spectrally accurate).
double area_by_quadrature(const RigidOrbit& orbit, int n) {
  const double T = orbit.period(), l = orbit.momentum();
  const double w = orbit.frequency();
  double sum = 0;
  for (int k = 0; k < n; ++k) {
    const double t = T * k / n;
    const Vector3d L = orbit.principal_momentum(t);
    // dL/dt in F_P from eq:eom with J diagonal.
    const Vector3d J = orbit.principal_moments();
    const Vector3d Ld = L.cross(L.cwiseQuotient(J));
    sum += -L.z() * (L.x() * Ld.y() - L.y() * Ld.x()) / (L.x() * L.x() + L.y() * L.y());
  }
  (void)w;
  return sum * T / n / l;
}

void check_orbit(const Matrix3d& inertia, const Vector3d& start, const char* label) {
  const RigidOrbit orbit(inertia, start);
  const double l = start.norm();
  // Near the separatrix the orbit's representation by (m, u0) has condition ~ 1 / sqrt(1 - m).
  const double at_zero = (orbit(0) - start).norm() / l;
  const double conditioning = orbit.parameter() < 1 ? 1 / std::sqrt(1 - orbit.parameter()) : 1;
  divecore::test::check(at_zero < 2e-15 * (1 + conditioning), std::string(label) + ": |L(0) - L0| / l = " + divecore::test::show(at_zero),
                        __FILE__, __LINE__);
  CHECK_CLOSE(orbit.energy(), divecore::energy(inertia, start), 1e-14);
  const double T = orbit.period();
  // Several periods, but at most 0.4 s at l = 100: near the separatrix the flow is unstable and the
  // period long, so a longer span measures the instability, not the solution.
  const double span = std::isfinite(T) ? std::min(3.3 * T, 40 / l) : 40 / l;
  // Against the numerical integration over several periods: 1e-10 relative.
  for (int k = 1; k <= 4; ++k) {
    const double t = span * k / 4;
    const Vector3d exact = orbit(t);
    const Vector3d numeric = integrate(inertia, start, t, 4000 * k);
    const double error = (exact - numeric).norm() / l;
    divecore::test::check(error < 1e-10, std::string(label) + ": |L_exact - L_numeric| / l = " + std::to_string(error) + " at t = " + std::to_string(t),
                          __FILE__, __LINE__);
    CHECK_CLOSE(exact.norm(), l, 1e-14);
    CHECK_CLOSE(divecore::energy(inertia, exact), orbit.energy(), 1e-13);
  }
  if (std::isfinite(T)) {
    CHECK((orbit(T) - start).norm() < 1e-12 * l);         // eq:T: back after one period
    CHECK((orbit(T / 2) - start).norm() > 1e-6 * l || (orbit(0) - orbit(T / 3)).norm() < 1e-12 * l);
  }
}

}  // namespace

int main() {
  const divecore::Body body = divecore::Body::frohlich();
  divecore::Shape du(2), uu(2), ud(2);
  du << 0, pi;
  uu << pi, pi;
  ud << pi, 0;
  const Matrix3d jt_frame = body.inertia(du);  // non-diagonal: goes through R_p
  const Matrix3d layout = body.inertia(uu);
  const double l = 100;
  const double X = -divecore::tilt(body, "LU");
  const Vector3d somersault(0, l, 0);

  // Stage 3 of tab:5stage: L3(0) = R_x(-X) (0, l, 0) (eq:L30), twisting region, s = +1, c = T3/4.
  const Vector3d l3 = divecore::rotation_x(-X) * somersault;
  const RigidOrbit stage3(jt_frame, l3);
  CHECK(stage3.region() == divecore::Region::twisting);
  CHECK(stage3.sign() == 1);
  CHECK_CLOSE(stage3.phase_shift(), stage3.period() / 4, 1e-9);  // eq:L3orbit
  // tab:5stage: T3 = 33.9610 / l printed; ours 33.936 / l (docs/conventions.md: 0.1 % from the rounded segment data).
  CHECK(std::abs(stage3.period() * l / 33.9610 - 1) < 2e-3);
  CHECK(std::abs(stage3.energy() / (l * l) / 0.0452 - 1) < 2e-3);  // E3 = 0.0452 l^2
  check_orbit(jt_frame, l3, "stage 3");
  {
    // eq:L3orbit: L3(t) = R_p L(t; E3, J_t, T3/4) passes L3(0) = R_x(-X) l.
    const RigidOrbit by_energy = RigidOrbit::from_energy(jt_frame, stage3.energy(), l, stage3.period() / 4);
    CHECK((by_energy(0) - l3).norm() < 1e-12 * l);
    CHECK((by_energy(0.123) - stage3(0.123)).norm() < 1e-12 * l);
    CHECK_CLOSE(divecore::period(jt_frame, stage3.energy(), l), stage3.period(), 1e-14);
    CHECK_CLOSE(divecore::solid_angle(jt_frame, stage3.energy(), l), stage3.solid_angle(), 1e-14);
    // Both regions and both senses from the energy alone.
    const Vector3d J = layout.diagonal();
    for (double fraction : {0.0, 0.2, 0.49, 0.51, 0.8, 1.0}) {
      const double lo = l * l / (2 * J.x()), hi = l * l / (2 * J.z());
      for (int s : {1, -1}) {
        const RigidOrbit o = RigidOrbit::from_energy(layout, lo + fraction * (hi - lo), l, 0.01, s);
        CHECK_CLOSE(o.energy(), lo + fraction * (hi - lo), 1e-14);
        CHECK_CLOSE(o.momentum(), l, 1e-15);
        CHECK_CLOSE(o.phase_shift(), 0.01, 1e-12);
      }
    }
    CHECK_THROWS(RigidOrbit::from_energy(layout, 0.9 * l * l / (2 * J.x()), l), std::domain_error);
    CHECK_THROWS(RigidOrbit::from_energy(layout, 1.1 * l * l / (2 * J.z()), l), std::domain_error);
    CHECK_THROWS(RigidOrbit::from_energy(layout, 300, -1), std::domain_error);
  }

  // Both regions, near the separatrix, equilibria, and random tilts in random frames.
  check_orbit(layout, divecore::rotation_x(-1.2) * somersault, "twisting, far");
  check_orbit(layout, Vector3d(60, 79, 15), "wobbling");
  check_orbit(jt_frame, Vector3d(-60, 79, -15), "wobbling, s = -1");
  check_orbit(layout, Vector3d(1e-4, 1, -1.5e-4).normalized() * l, "near the separatrix");
  check_orbit(layout, Vector3d(0, 0, -l), "pure twist");
  check_orbit(layout, Vector3d(l, 0, 0), "cartwheel");
  check_orbit(layout, somersault, "pure somersault (unstable)");
  {
    // Exactly on the separatrix: L from the hyperbolic solution, L_x/L_z = -a_x/a_z.
    const Vector3d J = layout.diagonal();
    const double ax = std::sqrt(J.x() * (J.y() - J.z()) / (J.y() * (J.x() - J.z())));
    const double az = std::sqrt(J.z() * (J.x() - J.y()) / (J.y() * (J.x() - J.z())));
    const double tau = 0.7;
    const Vector3d start = l * Vector3d(ax / std::cosh(tau), std::tanh(tau), -az / std::cosh(tau));
    const RigidOrbit sep(layout, start);
    CHECK(std::isinf(sep.period()));
    check_orbit(layout, start, "separatrix");
  }
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-1, 1);
  for (int trial = 0; trial < 20; ++trial) {
    const Eigen::Quaterniond q = Eigen::Quaterniond(u(rng), u(rng), u(rng), u(rng)).normalized();
    const Matrix3d frame = q.toRotationMatrix();
    // Distinct moments of a rigid body: J_z < J_y < J_x < J_y + J_z (the triangle inequality).
    const double jz = 0.65 + 0.35 * u(rng), jy = jz + 0.6 + 0.4 * u(rng), jx = jy + (0.5 + 0.4 * u(rng)) * jz;
    const Matrix3d inertia = frame * Vector3d(jx, jy, jz).asDiagonal() * frame.transpose();
    check_orbit(inertia, 50 * Vector3d(u(rng), u(rng), u(rng)), "random");
  }

  // eq:S against the area integral, in both regions; S -> 2 pi at the pure twist.
  int wobbling = 0;
  for (const Vector3d& start : {l3, Vector3d(10, 80, -59.16), Vector3d(0, 20, -97.9), Vector3d(-30, 60, 74.1),
                                Vector3d(60, 79, 15), Vector3d(95, 20, 3), Vector3d(-60, 79, 2),
                                Vector3d(60, -79, -2), Vector3d(99, 5, -1), Vector3d(-99, 5, -1)}) {
    const RigidOrbit orbit(jt_frame, start.normalized() * l);
    wobbling += orbit.region() == divecore::Region::wobbling;
    const double numeric = area_by_quadrature(orbit, 4000);
    divecore::test::check(std::abs(orbit.solid_angle() - numeric) < 1e-11,
                          "solid angle " + std::to_string(orbit.solid_angle()) + " vs area " + std::to_string(numeric),
                          __FILE__, __LINE__);
  }
  CHECK(wobbling == 5);
  CHECK_CLOSE(RigidOrbit(layout, Vector3d(1e-9, 0, -l)).solid_angle(), 2 * pi, 1e-12);
  CHECK_CLOSE(RigidOrbit(layout, Vector3d(1e-9, 0, l)).solid_angle(), 2 * pi, 1e-12);
  CHECK(std::abs(RigidOrbit(layout, Vector3d(l, 1e-9, 0)).solid_angle()) < 1e-12);
  CHECK_THROWS(RigidOrbit(layout, somersault).solid_angle(), std::domain_error);

  // Preconditions.
  CHECK_THROWS(RigidOrbit(layout, Vector3d::Zero()), std::invalid_argument);
  CHECK_THROWS(RigidOrbit(Matrix3d::Identity(), somersault), std::invalid_argument);
  CHECK_THROWS(RigidOrbit(layout, Vector3d(NAN, 1, 0)), std::invalid_argument);
  return divecore::test::report("test_rigid_orbit");
}
