// The kick model of sec:fastkick and sec:som2twi from C++: tab:5stage, tab:9stage, max twists,
// fig:E5tk, tab:som2twi.
//
// Tolerances. Printed values of the paper to PAPER = 2e-3 relative: the paper computed from Frohlich's
// unrounded segment data, and only Appendix A's rounded values (Body::frohlich()) exist in C++; they
// move everything by about 0.1 % (the README's Conventions and errata: T_3 = 33.936/l against the
// printed 33.961/l). Internal consistency is tight (1e-12 and below), each with its reason.
#include <divecore/divecore.hpp>

#include <cmath>
#include <string>

#include "check.hpp"

namespace {

constexpr double PAPER = 2e-3;

bool near(double value, double printed, double rel = PAPER) { return std::abs(value / printed - 1) <= rel; }

bool says(const divecore::DiveImpossible& e, const std::string& words) {
  return std::string(e.what()).find(words) != std::string::npos;
}

}  // namespace

int main() {
  using divecore::KickMechanism;
  const divecore::Body body = divecore::Body::frohlich();
  const double l = 100;

  // tab:5stage and tab:9stage: the timing coefficients (times x l).
  const divecore::KickCoefficients c5 = divecore::kick_coefficients(body, KickMechanism::five_stage);
  CHECK(near(c5.tau1_m, 64.7452) && near(c5.tau1_n, 19.4154));
  CHECK(near(c5.total_m, 129.4905) && near(c5.total_n, 4.8699));
  CHECK(near(c5.period3, 33.9610));
  const divecore::KickCoefficients c9 = divecore::kick_coefficients(body, KickMechanism::nine_stage);
  CHECK(near(c9.tau1_m, 64.7452) && near(c9.tau1_n, 6.5082) && near(c9.tau1_0, 12.9073));
  CHECK(near(c9.total_m, 129.4905) && near(c9.total_n, 1.6310) && near(c9.total_0, 3.2389));
  CHECK(near(c9.period5, 11.3854));
  // n = 1 of the 9-stage dive is the 5-stage dive (tight: only rounding between the two sums).
  CHECK_CLOSE(c9.tau1_n + c9.tau1_0, c5.tau1_n, 1e-13);
  CHECK(c9.tau1_m == c5.tau1_m);

  // sec:fastkick: at m = 1.5 at most 5 twists (5-stage) and 12 (9-stage); independent of l.
  CHECK(divecore::max_twists(body, 1.5, KickMechanism::five_stage) == 5);
  CHECK(divecore::max_twists(body, 1.5, KickMechanism::nine_stage) == 12);
  CHECK(divecore::max_twists(body, 1.5, KickMechanism::nine_stage, 37.0) == 12);
  CHECK_THROWS(divecore::max_twists(body, 0.1, KickMechanism::nine_stage), divecore::DiveImpossible);

  // The dives: the stage sums are the request (tight: tau_1 solves the somersault condition with
  // the closed form S, the run measures the areas by quadrature to 1e-13), whole twists.
  for (const auto& [m, n] : {std::pair{1.5, 5}, std::pair{2.5, 3}, std::pair{1.0, 1}, std::pair{1.5, 12}}) {
    for (KickMechanism mech : {KickMechanism::five_stage, KickMechanism::nine_stage}) {
      if (n > divecore::max_twists(body, m, mech)) {
        try {
          (void)(mech == KickMechanism::five_stage ? divecore::five_stage_kick_dive(body, m, n, l)
                                                   : divecore::nine_stage_kick_dive(body, m, n, l));
          CHECK(!"an impossible dive was built");
        } catch (const divecore::DiveImpossible& e) {
          CHECK(says(e, "twists is the most this"));
        }
        continue;
      }
      const divecore::KickDive dive = mech == KickMechanism::five_stage ? divecore::five_stage_kick_dive(body, m, n, l)
                                                                        : divecore::nine_stage_kick_dive(body, m, n, l);
      CHECK(std::abs(dive.total_somersaults - m) < 1e-12);
      CHECK(std::abs(dive.total_twists - n) < 1e-12);
      CHECK(dive.rows.front().duration > 0 && dive.rows.front().duration == dive.rows.back().duration);
      double sum = 0;
      for (const divecore::KickStage& row : dive.rows) {
        sum += row.duration;
        CHECK(std::abs(row.twists - std::round(2 * row.twists) / 2) < 1e-12);  // whole or half periods
      }
      CHECK(dive.total_time == sum);
      const divecore::KickCoefficients& c = dive.coefficients;
      CHECK_CLOSE(dive.total_time * l, c.total_m * m - c.total_n * n - c.total_0, 1e-12);
      // The whole sequence run (exact rests): m somersaults, back to (0, l, 0) before the final rest.
      divecore::RunOptions exact;
      exact.exact_rigid = true;
      const divecore::SequenceSummary run =
          divecore::run_sequence(body, dive.stages, Eigen::Vector3d(0, l, 0), Eigen::Vector4d(1, 0, 0, 0), exact);
      CHECK(std::abs(run.somersaults - m) < 1e-9);
      CHECK((run.stages[run.stages.size() - 2].end - Eigen::Vector3d(0, l, 0)).norm() < 1e-9 * l);
    }
  }
  const divecore::KickDive five = divecore::five_stage_kick_dive(body, 1.5, 5, l);
  CHECK(five.rows.size() == 3 && five.rows[1].shape == "DU" && std::isinf(five.rows[0].period));
  CHECK(near(five.rows[0].energy / (l * l), 0.0243) && near(five.rows[1].energy / (l * l), 0.0452));
  CHECK(near(five.rows[0].somersault_rate / l, 0.04852) && near(five.rows[1].somersault_rate / l, 0.05548));
  CHECK(near(five.rows[1].twist_rate / l, 0.18501));
  CHECK_CLOSE(five.rows[1].phase_shift / five.rows[1].period, 0.25, 1e-12);  // eq:L3orbit: c = T_3 / 4
  const divecore::KickDive nine = divecore::nine_stage_kick_dive(body, 1.5, 5, l);
  CHECK(near(nine.rows[2].energy / (l * l), 0.1835) && near(nine.rows[2].period * l, 11.3854));
  CHECK(near(nine.rows[2].somersault_rate / l, 0.05547) && near(nine.rows[2].twist_rate / l, 0.55187));
  CHECK(near(nine.rows[1].duration * l, 16.9805) && nine.rows[1].duration == nine.rows[3].duration);
  // L_5(0) = -R_x(X + Y + 2p) l (tight: half a period of the exact orbit).
  CHECK((nine.rows[2].initial + divecore::rotation_x(nine.X + nine.Y + 2 * nine.p) * Eigen::Vector3d(0, l, 0)).norm() <
        1e-12 * l);

  try {
    (void)divecore::five_stage_kick_dive(body, 1.5, 6, l);
    CHECK(!"1.5 somersaults with 6 twists were built");
  } catch (const divecore::DiveImpossible& e) {
    CHECK(says(e, "5 twists is the most this 5-stage dive allows with 1.5 somersaults: with 6 the time in pure "
                  "somersault would be negative (tau_1 = "));
  }
  try {
    (void)divecore::nine_stage_kick_dive(body, 0.1, 1, l);
    CHECK(!"0.1 somersaults with a twist were built");
  } catch (const divecore::DiveImpossible& e) {
    CHECK(says(e, "0.1 somersaults are too few for any twist in the 9-stage dive"));
  }
  CHECK_THROWS(divecore::five_stage_kick_dive(body, -1, 5, l), std::domain_error);
  CHECK_THROWS(divecore::five_stage_kick_dive(body, 1.5, 0, l), std::invalid_argument);
  CHECK_THROWS(divecore::nine_stage_kick_dive(body, 1.5, 5, std::nan("")), std::invalid_argument);

  // fig:E5tk: the maxima at T_3 / 2 (found, not assumed: to 1e-9, the argmax's accuracy is
  // ~sqrt(eps / kappa) before the slope refines it), 0.0885 l^2 (HU) and the 9-stage's E_5 (HL).
  const divecore::KickTiming hu(body, "HU", l), hl(body, "HL", l);
  const double T3 = hu.orbit3().period();
  const auto [t_hu, e_hu] = hu.maximum();
  const auto [t_hl, e_hl] = hl.maximum();
  CHECK_CLOSE(t_hu / T3, 0.5, 1e-9);
  CHECK_CLOSE(t_hl / T3, 0.5, 1e-9);
  CHECK(near(e_hu / (l * l), 0.0885) && near(e_hl / (l * l), 0.1835));
  CHECK_CLOSE(e_hl, nine.rows[2].energy, 1e-12);
  CHECK(std::abs(hu.slope(t_hu)) < 1e-9 * e_hu / T3);
  const std::vector<double> curve = divecore::kick_timing_curve(body, "HU", {0.0, T3 / 4, T3 / 2, T3}, l);
  CHECK_CLOSE(curve[0], hu.wobbling_threshold(), 1e-12);  // the HU kick undoes the LU kick: E_1
  CHECK(curve[1] < e_hu && curve[2] <= e_hu && curve[1] > hu.wobbling_threshold());
  CHECK_THROWS(divecore::kick_timing_curve(body, "HU", {-1.0}, l), std::domain_error);
  CHECK_THROWS(divecore::KickTiming(body, "LU", l), std::invalid_argument);

  // tab:som2twi: two tau_7 roots symmetric about T_7 / 2 (time reversal of the orbit), the paper's
  // earlier 3.4946/l and tau_9 = 4.0735/l; the sequence ends in the pure twist (tight, 1e-9 l).
  const divecore::Som2Twi s2t = divecore::som2twi(body, l);
  CHECK(s2t.tau7_roots.size() == 2 && s2t.tau9_roots.size() == 2 && s2t.rows.size() == 6);
  CHECK(near(s2t.tau7_roots[0] * l, 3.4946) && near(s2t.tau9_roots[0] * l, 4.0735));
  CHECK_CLOSE(s2t.tau7_roots[0] + s2t.tau7_roots[1], s2t.rows[3].period, 1e-10);
  CHECK(near(s2t.rows[3].energy / (l * l), 0.3786) && near(s2t.rows[4].energy / (l * l), 0.4996));
  CHECK(near(s2t.E_t / (l * l), 0.5022) && near(s2t.T_t * l, 6.2553));
  for (int root : {0, 1}) {
    divecore::RunOptions exact;
    exact.exact_rigid = true;
    const divecore::SequenceSummary run = divecore::run_sequence(
        body, divecore::som2twi_stages(s2t, root, 0.1, 0.05), Eigen::Vector3d(0, l, 0), Eigen::Vector4d(1, 0, 0, 0), exact);
    CHECK((run.stages[run.stages.size() - 2].end - Eigen::Vector3d(0, 0, -l)).norm() < 1e-9 * l);
  }
  CHECK_THROWS(divecore::som2twi_stages(s2t, 2, 0, 0), std::invalid_argument);
  CHECK_THROWS(divecore::som2twi_stages(s2t, 0, -1, 0), std::domain_error);
  return divecore::test::report("test_kick_dives");
}
