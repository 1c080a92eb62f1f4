// The body model: C_i, I, A against the joint condition, finite differences, the closed forms of
// app:components and the numbers of app:modelparameters; the kick tilts X and Y (eq:tilt).
#include <divecore/divecore.hpp>

#include <random>

#include "check.hpp"

using divecore::Body;
using divecore::Shape;
using Eigen::Matrix3d;
using Eigen::Vector3d;

namespace {

constexpr double pi = 3.14159265358979323846;

Shape shape(std::initializer_list<double> values) {
  Shape s(static_cast<int>(values.size()));
  int k = 0;
  for (double v : values) s[k++] = v;
  return s;
}

/// A four-segment body that is not of the paper's form: arms on different axes and a hip joint.
Body general_body() {
  using divecore::Segment;
  Segment trunk{"trunk", 40, Vector3d(6, 5.6, 0.5).asDiagonal(), -1, Vector3d::Zero(), Vector3d::Zero(),
                Vector3d::UnitX(), 1, -1};
  Matrix3d arm = Vector3d(0.19, 0.185, 0.01).asDiagonal();
  Segment left{"left", 4, arm, 0, Vector3d(0.05, 0.2, 0.5), Vector3d(0, 0.01, 0.3), Vector3d(1, 0.2, 0), 1, 0};
  Segment right{"right", 3.5, arm, 0, Vector3d(0, -0.21, 0.48), Vector3d(0, 0, 0.31), Vector3d::UnitX(), -1, 1};
  Segment legs{"legs", 25, Vector3d(4, 4.2, 0.3).asDiagonal(), 0, Vector3d(0, 0, -0.4), Vector3d(0, 0, 0.45),
               Vector3d::UnitY(), 1, 2};
  Segment forearm{"forearm", 1.5, Vector3d(0.05, 0.05, 0.004).asDiagonal(), 1, Vector3d(0, 0, -0.15),
                  Vector3d(0, 0, 0.12), Vector3d::UnitX(), 1, 3};
  // The hip flexes both ways: its range is [-pi/2, pi/2].
  return Body({trunk, left, right, legs, forearm}, {"a", "b", "hip", "elbow"},
              {{0, pi}, {0, pi}, {-pi / 2, pi / 2}, {0, pi}});
}

void test_joint_condition(const Body& body, const Shape& s) {
  const divecore::Pose p = body.pose(s);
  Vector3d moment = Vector3d::Zero();
  for (int i = 0; i < p.segments; ++i) moment += body.segments()[i].mass * p.centre[i];
  CHECK(moment.norm() < 1e-13);  // sum m_i C_i = 0
  for (int i = 1; i < p.segments; ++i) {  // eq:jointcond
    const auto& seg = body.segments()[i];
    const Vector3d lhs = p.centre[i] + p.rotation[i] * seg.joint_on_self;
    const Vector3d rhs = p.centre[seg.parent] + p.rotation[seg.parent] * seg.joint_on_parent;
    CHECK((lhs - rhs).norm() < 1e-14);
  }
}

/// eq:A by central differences of C_i and R_i along shape + t rate.
Vector3d momentum_shift_by_differences(const Body& body, const Shape& s, const Shape& rate) {
  const double h = 1e-5;
  const divecore::Pose p = body.pose(s), plus = body.pose(s + h * rate), minus = body.pose(s - h * rate);
  Vector3d a = Vector3d::Zero();
  for (int i = 0; i < p.segments; ++i) {
    const auto& seg = body.segments()[i];
    const Vector3d cdot = (plus.centre[i] - minus.centre[i]) / (2 * h);
    const Matrix3d omega_hat = p.rotation[i].transpose() * (plus.rotation[i] - minus.rotation[i]) / (2 * h);
    const Vector3d omega(omega_hat(2, 1), omega_hat(0, 2), omega_hat(1, 0));
    a += seg.mass * p.centre[i].cross(cdot) + p.rotation[i] * seg.inertia * omega;
  }
  return a;
}

}  // namespace

int main() {
  const Body body = Body::frohlich();
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> angle(0, pi), rate(-5, 5);

  // app:modelparameters: M = 75.639 kg (tab:dimensions).
  CHECK_CLOSE(body.mass(), 75.639, 1e-12);

  // I_s at UU: the printed diag(21.3188, 20.6091, 0.9956); the segment data give I_s,z = 0.9948
  // (docs/conventions.md erratum: the paper used unrounded segment data), so x, y to the printed 4 decimals.
  const Matrix3d layout = body.inertia(shape({pi, pi}));
  // The segment data have 3 to 4 significant digits: x and y agree to 1e-5 relative.
  CHECK(std::abs(layout(0, 0) / 21.3188 - 1) < 1e-5);
  CHECK(std::abs(layout(1, 1) / 20.6091 - 1) < 1e-5);
  CHECK_CLOSE(layout(2, 2), 0.9948, 1e-4);
  CHECK(std::abs(layout(1, 2)) < 1e-12 && std::abs(layout(0, 1)) < 1e-14);

  // J_t at DU and UD: the printed diag(18.3745, 17.6925, 0.9679); ours J_t,z = 0.9671 (docs/conventions.md).
  for (const Shape& s : {shape({0, pi}), shape({pi, 0})}) {
    const divecore::PrincipalAxes j = divecore::principal_axes(body.inertia(s));
    CHECK(j.about_x);
    CHECK_CLOSE(j.moments[0], 18.3745, 1e-4);
    CHECK_CLOSE(j.moments[1], 17.6925, 1e-4);
    CHECK_CLOSE(j.moments[2], 0.9671, 1e-4);
    const Matrix3d diag = j.rotation.transpose() * body.inertia(s) * j.rotation;  // eq:J
    CHECK((diag - Matrix3d(j.moments.asDiagonal())).norm() < 1e-13);
  }
  // DU and UD are mirror images: p(UD) = -p(DU).
  CHECK_CLOSE(divecore::principal_axes(body.inertia(shape({0, pi}))).angle,
              -divecore::principal_axes(body.inertia(shape({pi, 0}))).angle, 1e-15);

  // app:components: a_0..a_7 derived from the segment data equal the printed, 3-decimal values
  // (half a unit of the last digit), except a_6 = 1.74744 against 1.748: a_6 - 2 a_4 = I_s,z, the
  // entry docs/conventions.md lists as computed from unrounded data (0.9948 against 0.9956).
  const divecore::AbductionModel model(body);
  const double printed[8] = {18.298, 0.774, 0.340, 0.038, 0.376, 16.836, 1.748, 0.758};
  for (int k = 0; k < 8; ++k) {
    const double tolerance = k == 6 ? 1e-3 : 5e-4 + 1e-12;
    CHECK(std::abs(model.constants()[k] - printed[k]) <= tolerance);
  }

  for (int trial = 0; trial < 200; ++trial) {
    const Shape s = shape({angle(rng), angle(rng)});
    const Shape r = shape({rate(rng), rate(rng)});
    test_joint_condition(body, s);
    // The closed forms of app:components against the general sums eq:I and eq:A.
    CHECK((model.inertia(s[0], s[1]) - body.inertia(s)).norm() < 1e-13);
    const Eigen::Vector2d coefficients = model.momentum_coefficients(s[0], s[1]);
    const Vector3d closed(coefficients.dot(Eigen::Vector2d(r[0], r[1])), 0, 0);
    CHECK((closed - body.momentum_shift(s, r)).norm() < 1e-13);
    // eq:A against finite differences of C_i and R_i.
    CHECK((momentum_shift_by_differences(body, s, r) - body.momentum_shift(s, r)).norm() < 1e-8);
    // Mirror symmetry y -> -y swaps the arms.
    const Matrix3d mirror = Vector3d(1, -1, 1).asDiagonal();
    CHECK((mirror * body.inertia(s) * mirror - body.inertia(shape({s[1], s[0]}))).norm() < 1e-13);
  }

  // The general tree: a body with a hip, an elbow and a tilted shoulder axis.
  const Body tree = general_body();
  for (int trial = 0; trial < 100; ++trial) {
    const Shape s = shape({angle(rng), angle(rng), angle(rng) - pi / 2, angle(rng)});
    const Shape r = shape({rate(rng), rate(rng), rate(rng), rate(rng)});
    test_joint_condition(tree, s);
    const Matrix3d i = tree.inertia(s);
    CHECK((i - i.transpose()).norm() < 1e-14);
    CHECK(Eigen::SelfAdjointEigenSolver<Matrix3d>(i).eigenvalues().minCoeff() > 0);
    const Vector3d a = tree.momentum_shift(s, r);
    CHECK((momentum_shift_by_differences(tree, s, r) - a).norm() < 1e-8 * (1 + a.norm()));
    CHECK((tree.momentum_shift(s, 2.5 * r) - 2.5 * a).norm() < 1e-13 * (1 + a.norm()));  // linear in the rate
  }
  CHECK_THROWS(divecore::AbductionModel{tree}, std::invalid_argument);

  // eq:tilt: X ~ 0.147, Y ~ 0.330 (sec:fastkick, printed to 3 decimals), with the signs of fig:fastkicks.
  const double x = -divecore::tilt(body, "LU"), y = divecore::tilt(body, "HL");
  CHECK(std::abs(x - 0.147) < 5e-4);
  CHECK(std::abs(y - 0.330) < 5e-4);
  CHECK_CLOSE(divecore::tilt(body, "UL"), x, 1e-14);
  CHECK_CLOSE(divecore::tilt(body, "HU"), x, 1e-14);
  CHECK_CLOSE(divecore::tilt(body, "UH"), -x, 1e-14);
  CHECK_CLOSE(divecore::tilt(body, "LH"), -y, 1e-14);
  // Quadrature converged: a composite 4000-panel Simpson rule agrees.
  {
    const divecore::ArmPath path = divecore::arm_path("HL");
    const Shape delta = path.to - path.from;
    const auto f = [&](double s) {
      const Shape a = path.from + s * delta;
      return body.momentum_shift(a, delta).x() / body.inertia(a)(0, 0);
    };
    const int n = 4000;
    double simpson = f(0) + f(1);
    for (int k = 1; k < n; ++k) simpson += (k % 2 ? 4 : 2) * f(double(k) / n);
    CHECK_CLOSE(simpson / (3 * n), y, 1e-13);
  }

  // Preconditions.
  CHECK_THROWS(body.inertia(shape({0.1})), std::invalid_argument);
  CHECK_THROWS(body.inertia(shape({NAN, 0.1})), std::invalid_argument);
  CHECK_THROWS(divecore::arm_path("XU"), std::invalid_argument);
  {
    auto segments = body.segments();
    segments[1].mass = -1;
    CHECK_THROWS(Body(segments, body.coordinates()), std::domain_error);
    segments = body.segments();
    segments[0].inertia = Vector3d(1, 1, 3).asDiagonal();  // violates the triangle inequality
    CHECK_THROWS(Body(segments, body.coordinates()), std::domain_error);
    segments = body.segments();
    segments[2].coordinate = 0;  // alpha_r drives nothing
    CHECK_THROWS(Body(segments, body.coordinates()), std::invalid_argument);
  }
  return divecore::test::report("test_body");
}
