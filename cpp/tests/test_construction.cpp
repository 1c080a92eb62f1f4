// The dive constructions of sec:513XD from C++: the 513XD, a 5-stage dive, impossible requests.
#include <divecore/divecore.hpp>

#include "check.hpp"

int main() {
  const divecore::Body body = divecore::Body::frohlich();
  divecore::DiveRequest request;  // 1.5 somersaults, 5 twists, l = 100, tau_shape = 0.25
  const divecore::Dive dive = divecore::build_nine_stage(body, request);
  CHECK(dive.stages.size() == 9);
  CHECK(std::abs(dive.summary.somersaults - 1.5) < 1e-9);
  CHECK(std::abs(dive.summary.twists - 5) < 1e-6);
  CHECK(dive.return_error < 1e-7);
  CHECK(dive.whole_periods5 == 2);  // NOTES.md: stage 5 lasts (k + 0.798) T_5 with k + 3 twists
  // fig:E5slow: maximum 1801.23 (0.1 %, NOTES.md); tab:513XD total time 1.800 s.
  CHECK(std::abs(dive.energy5 / 1801.23 - 1) < 2e-3);
  CHECK(std::abs(dive.summary.duration - 1.8) < 5e-3);
  // Symmetric timings.
  CHECK_CLOSE(dive.stages[2].duration(), dive.stages[6].duration(), 1e-15);
  CHECK_CLOSE(dive.stages[0].duration(), dive.stages[8].duration(), 1e-15);
  // E_7 = E_3 (the tangency of fig:E7slow) and E_9 = E_1.
  CHECK(std::abs(dive.summary.stages[6].energy / dive.summary.stages[2].energy - 1) < 1e-8);
  CHECK(std::abs(dive.summary.stages[8].energy / dive.summary.stages[0].energy - 1) < 1e-8);

  divecore::DiveRequest one = request;
  one.twists = 1;
  CHECK_THROWS(divecore::build_nine_stage(body, one), divecore::DiveImpossible);
  const divecore::Dive five = divecore::build_five_stage(body, one);
  CHECK(five.stages.size() == 5);
  CHECK(std::abs(five.summary.twists - 1) < 1e-6);
  CHECK(std::abs(five.summary.somersaults - 1.5) < 1e-9);

  divecore::DiveRequest few = request;
  few.somersaults = 0.5;
  CHECK_THROWS(divecore::build_nine_stage(body, few), divecore::DiveImpossible);
  // Long final pure somersaults: 6 somersaults hold (the unstable equilibrium amplifies the return
  // error to ~1e-8), 8 do not (~1e-4): refused with the reason, not a failed internal check.
  divecore::DiveRequest six = request;
  six.somersaults = 6;
  CHECK(divecore::build_nine_stage(body, six).somersault_error < 1e-6);
  divecore::DiveRequest eight = request;
  eight.somersaults = 8;
  CHECK_THROWS_WITH(divecore::build_nine_stage(body, eight), divecore::DiveImpossible, "unstable equilibrium",
                    "fewer somersaults");
  divecore::DiveRequest bad = request;
  bad.l = -1;
  CHECK_THROWS(divecore::build_nine_stage(body, bad), std::domain_error);
  return divecore::test::report("test_construction");
}
