// A C++ program using the installed divecore: the model's I_s, J_t, X and Y (app:modelparameters,
// eq:tilt), a kick-timing scan E_5(tau_3) on all cores (fig:E5slow) and the 513XD (tab:513XD).
#include <divecore/divecore.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>

int main() {
  using divecore::Shape;
  const double pi = 3.14159265358979323846;
  const divecore::Body body = divecore::Body::frohlich();
  const auto shape = [](double left, double right) { Shape s(2); s << left, right; return s; };
  const Eigen::Matrix3d is = body.inertia(shape(pi, pi));
  const divecore::PrincipalAxes jt = divecore::principal_axes(body.inertia(shape(0, pi)));
  const double x = -divecore::tilt(body, shape(pi, pi), shape(0, pi));  // LU gives R_x(-X)
  const double y = divecore::tilt(body, shape(0, pi), shape(pi, 0));    // HL gives R_x(Y)
  std::printf("divecore %s (headers %s), Eigen %s\n", divecore::version(), DIVECORE_VERSION,
              divecore::eigen_version());
  std::printf("I_s = diag(%.4f, %.4f, %.4f)\nJ_t = diag(%.4f, %.4f, %.4f)\nX = %.4f, Y = %.4f\n", is(0, 0),
              is(1, 1), is(2, 2), jt.moments[0], jt.moments[1], jt.moments[2], x, y);

  // fig:E5slow: after the LU move from (0, l, 0), the DU rest for tau_3, then the HL move.
  using divecore::Stage;
  const Eigen::Vector3d l3 = divecore::run_stage(body, Stage::move("LU", 0.25), Eigen::Vector3d(0, 100, 0),
                                                 Eigen::Vector4d(1, 0, 0, 0)).end;
  divecore::ScanAxis tau3;
  tau3.stage = 0;
  for (int k = 0; k < 2000; ++k) tau3.values.push_back(0.1 * k / 1999);
  const divecore::ScanResult scan =
      divecore::scan(body, {Stage::rest("DU", 0), Stage::move("HL", 0.25)}, l3, {tau3}, {}, 0, false, false);
  const auto best = std::max_element(scan.energy.begin(), scan.energy.end()) - scan.energy.begin();
  std::printf("E5 scan: %zu timings, maximum %.2f J at tau3 = %.4f s\n", scan.points, scan.energy[best],
              tau3.values[best]);

  const divecore::Dive dive = divecore::build_nine_stage(body, divecore::DiveRequest{});
  std::printf("513XD: %.4f s, %.3f somersaults, %.3f twists\n", dive.summary.duration, dive.summary.somersaults,
              dive.summary.twists);
  const bool ok = std::strcmp(divecore::version(), DIVECORE_VERSION) == 0 && std::abs(x - 0.147) < 1e-3 &&
                  std::abs(y - 0.330) < 1e-3 && std::abs(scan.energy[best] / 1802.33 - 1) < 1e-4 &&
                  std::abs(dive.summary.twists - 5) < 1e-6;
  return ok ? 0 : 1;
}
