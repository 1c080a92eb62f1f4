/// @file constants.hpp The mathematical constants of the library, defined once.
#pragma once

namespace divecore {

inline constexpr double pi = 3.141592653589793116;  ///< the double nearest to pi
inline constexpr double two_pi = 2 * pi;
inline constexpr double half_pi = pi / 2;

namespace detail {
inline constexpr double pi_lo = 1.2246467991473531772e-16;  ///< pi - divecore::pi, for exact reductions
}  // namespace detail

}  // namespace divecore
