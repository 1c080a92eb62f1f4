// A C++ program using the installed divecore: the model's I_s, J_t, X and Y (app:modelparameters, eq:tilt).
#include <divecore/divecore.hpp>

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
  const bool ok = std::strcmp(divecore::version(), DIVECORE_VERSION) == 0 && std::abs(x - 0.147) < 1e-3 &&
                  std::abs(y - 0.330) < 1e-3;
  return ok ? 0 : 1;
}
