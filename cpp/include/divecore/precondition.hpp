/// @file precondition.hpp Checks of arguments: a violated precondition throws with a message naming the argument.
#pragma once

#include <Eigen/Core>
#include <cmath>
#include <cstdlib>
#include <sstream>
#include <stdexcept>
#include <string>

namespace divecore::detail {

/// The shortest decimal form of v that reads back as v (at most 17 significant digits).
inline std::string format_value(double v) {
  std::string text;
  for (int digits = 15; digits <= 17; ++digits) {
    std::ostringstream os;
    os.precision(digits);
    os << v;
    text = os.str();
    if (!std::isfinite(v) || std::strtod(text.c_str(), nullptr) == v) break;
  }
  return text;
}

/// "(x, y, z)" of a vector's entries, each as format_value.
template <class Vector>
std::string format_vector(const Vector& v) {
  std::string out = "(";
  for (Eigen::Index k = 0; k < v.size(); ++k) out += (k ? ", " : "") + format_value(v[k]);
  return out + ")";
}

/// Throws std::invalid_argument unless every entry of v is finite ("fn: arg = (nan, 0, 0) is not finite").
template <class Vector>
void require_finite_vector(const char* fn, const char* arg, const Vector& v) {
  for (Eigen::Index k = 0; k < v.size(); ++k) {
    if (!std::isfinite(v[k])) throw std::invalid_argument(std::string(fn) + ": " + arg + " = " + format_vector(v) + " is not finite");
  }
}

/// The largest |L| (kg m^2/s; and l) the core takes: its square, 1e300, and energies l^2 / 2J for
/// moments of inertia down to 1e-8 kg m^2 stay finite. (A diver's l is about 100.)
inline constexpr double kMaxMomentum = 1e150;

/// |v| without overflow or underflow in the squares.
template <class Vector>
double safe_norm(const Vector& v) {
  const double scale = v.cwiseAbs().maxCoeff();
  if (!(scale > 0) || !std::isfinite(scale)) return scale;
  return scale * (v / scale).norm();
}

/// Throws std::invalid_argument unless every entry of the momentum L is finite, std::domain_error
/// unless |L| <= kMaxMomentum ("fn: L0 = (1e+160, 1e+160, 0) is too large: |L| = 1.4e+160 is
/// outside [0, 1e150] (|L|^2 would overflow)").
template <class Vector>
void require_momentum(const char* fn, const char* arg, const Vector& v) {
  require_finite_vector(fn, arg, v);
  const double norm = safe_norm(v);
  if (!(norm <= kMaxMomentum)) {
    throw std::domain_error(std::string(fn) + ": " + arg + " = " + format_vector(v) + " is too large: |" + arg + "| = " +
                            format_value(norm) + " is outside [0, 1e150] (|L|^2 would overflow)");
  }
}

/// Throws std::invalid_argument unless v is finite ("fn: arg = nan is not finite").
inline void require_finite(const char* fn, const char* arg, double v) {
  if (!std::isfinite(v)) {
    throw std::invalid_argument(std::string(fn) + ": " + arg + " = " + format_value(v) + " is not finite");
  }
}

/// Throws std::domain_error ("fn: arg = v is outside range") unless ok.
inline void require_in(bool ok, const char* fn, const char* arg, double v, const char* range) {
  if (!ok) {
    throw std::domain_error(std::string(fn) + ": " + arg + " = " + format_value(v) + " is outside " + range);
  }
}

/// Throws std::invalid_argument with "fn: what".
[[noreturn]] inline void fail(const char* fn, const std::string& what) {
  throw std::invalid_argument(std::string(fn) + ": " + what);
}

/// Throws std::domain_error with "fn: what": a finite value outside its valid range.
[[noreturn]] inline void fail_range(const char* fn, const std::string& what) {
  throw std::domain_error(std::string(fn) + ": " + what);
}

/// Throws std::invalid_argument with "fn: what" unless ok. (Use DIVECORE_REQUIRE where the
/// message is built from pieces: it builds it only on failure, so hot paths do not allocate.)
inline void require(bool ok, const char* fn, const std::string& what) {
  if (!ok) fail(fn, what);
}
inline void require(bool ok, const char* fn, const char* what) {
  if (!ok) fail(fn, what);
}

}  // namespace divecore::detail

/// Throws std::invalid_argument("fn: what") unless ok (malformed input); `what` is evaluated only on failure.
#define DIVECORE_REQUIRE(ok, fn, what)                       \
  do {                                                      \
    if (!(ok)) ::divecore::detail::fail((fn), (what));      \
  } while (0)

/// Throws std::domain_error("fn: what") unless ok (a finite value outside its valid range, e.g. a
/// count or an index; require_in for a double); `what` is evaluated only on failure.
#define DIVECORE_REQUIRE_IN(ok, fn, what)                     \
  do {                                                      \
    if (!(ok)) ::divecore::detail::fail_range((fn), (what)); \
  } while (0)
