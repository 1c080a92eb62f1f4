/// @file check.hpp A minimal test harness: CHECK prints each failure, report() gives the exit status.
#pragma once

#include <cmath>
#include <cstdio>
#include <exception>
#include <string>

namespace divecore::test {

inline int& failures() {
  static int count = 0;
  return count;
}
inline int& checks() {
  static int count = 0;
  return count;
}

inline void check(bool ok, const std::string& what, const char* file, int line) {
  ++checks();
  if (!ok) {
    ++failures();
    std::printf("FAIL %s:%d: %s\n", file, line, what.c_str());
  }
}

/// |a - b| <= tol * max(1, |b|)
inline bool close(double a, double b, double tol) { return std::abs(a - b) <= tol * std::fmax(1.0, std::abs(b)); }

inline std::string show(double v) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.17g", v);
  return buffer;
}

inline int report(const char* suite) {
  std::printf("%s: %d checks, %d passed, %d failed\n", suite, checks(), checks() - failures(), failures());
  return failures() == 0 ? 0 : 1;
}

}  // namespace divecore::test

#define CHECK(cond) ::divecore::test::check((cond), #cond, __FILE__, __LINE__)
#define CHECK_CLOSE(a, b, tol)                                                                  \
  ::divecore::test::check(::divecore::test::close((a), (b), (tol)),                             \
                          std::string(#a " ~ " #b ": ") + ::divecore::test::show(a) + " vs " +  \
                              ::divecore::test::show(b),                                        \
                          __FILE__, __LINE__)
#define CHECK_THROWS(expr, type)             \
  do {                                       \
    bool thrown = false;                     \
    try {                                    \
      (void)(expr);                          \
    } catch (const type&) {                  \
      thrown = true;                         \
    }                                        \
    CHECK(thrown && #expr " throws " #type); \
  } while (0)

/// expr throws `type` whose what() contains every one of the strings `parts` (the argument's name,
/// its value, the valid range); any other exception is a failure, not a crash.
#define CHECK_THROWS_WITH(expr, type, ...)                                                      \
  do {                                                                                          \
    std::string caught = "nothing";                                                             \
    bool matched = false;                                                                       \
    try {                                                                                       \
      (void)(expr);                                                                             \
    } catch (const type& e) {                                                                   \
      caught = e.what();                                                                        \
      matched = true;                                                                           \
      for (const char* part : {__VA_ARGS__}) matched = matched && caught.find(part) != std::string::npos; \
    } catch (const std::exception& e) {                                                         \
      caught = std::string("another exception: ") + e.what();                                   \
    }                                                                                           \
    ::divecore::test::check(matched, std::string(#expr " throws " #type " naming " #__VA_ARGS__ ", got: ") + caught, \
                            __FILE__, __LINE__);                                                \
  } while (0)
