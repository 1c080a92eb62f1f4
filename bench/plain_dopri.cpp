// Benchmark 2, baseline (c): a plain C++ Dormand-Prince 5(4) loop for the realistic
// kick-timing scan E5(tau3), written WITHOUT divecore's abstractions: its own Butcher tableau, a
// plain step-size controller (RMS error norm, safety 0.9, factors 0.2..10, Hairer's initial
// step, FSAL) and the closed-form right-hand side of app:components (scalar math, 2x2 block
// solved by hand). Both stages are integrated numerically: the rigid DU stage for tau3, then the
// HL move (cubic arm schedule). Compiled by bench_scan.py with `g++ -O2 -std=c++17`.
//
// stdin:  l  a0 .. a7  shape_time  rtol  atol  repeat  n  tau_1 .. tau_n
// stdout: "L3 x y z"           the end of the LU move from (0, l, 0) (computed once, not timed)
//         "time_us T"          best over `repeat` runs of the whole scan (all n timings), std::chrono
//         "rhs_calls C R"      right-hand-side calls of one whole scan (all n timings), C in all,
//                              R of them in the rigid stage
//         then n lines, E5 for each tau (%.17g)
#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <vector>

using Vec = std::array<double, 3>;

static double a[8];
static long rhs_calls = 0;

// The shape (alpha_l, alpha_r) and its velocity at time t.
struct Schedule {
  double l0, l1, r0, r1, tau;  // tau <= 0: at rest in (l0, r0)
  void at(double t, double& al, double& ar, double& dal, double& dar) const {
    if (tau <= 0) { al = l0; ar = r0; dal = dar = 0; return; }
    const double s = t / tau, p = 3 * s * s - 2 * s * s * s, dp = (6 * s - 6 * s * s) / tau;
    al = l0 + (l1 - l0) * p; ar = r0 + (r1 - r0) * p;
    dal = (l1 - l0) * dp; dar = (r1 - r0) * dp;
  }
};

// Omega = I^-1 (L - A) from the closed forms of app:components.
static Vec omega(const Vec& L, double al, double ar, double dal, double dar) {
  const double cl = std::cos(al), cr = std::cos(ar), sl = std::sin(al), sr = std::sin(ar);
  const double c2 = std::cos(2 * al) + std::cos(2 * ar), s2 = std::sin(2 * al) - std::sin(2 * ar);
  const double cs = std::cos(al + ar);
  const double Ixx = a[0] - 2 * a[1] * (cl + cr) + 2 * a[2] * (sl + sr) - 2 * a[3] * cs;
  const double Iyy = a[5] - 2 * a[1] * (cl + cr) + a[4] * c2 - 2 * a[3] * cl * cr;
  const double Izz = a[6] + 2 * a[2] * (sl + sr) - a[4] * c2 + 2 * a[3] * sl * sr;
  const double Iyz = a[2] * (cl - cr) - a[1] * (sl - sr) + a[4] * s2 - a[3] * std::sin(al - ar);
  const double Al = a[7] - a[1] * cl + a[2] * sl - a[3] * cs;
  const double Ar = -a[7] + a[1] * cr - a[2] * sr + a[3] * cs;
  const double mx = L[0] - (Al * dal + Ar * dar), my = L[1], mz = L[2];
  const double det = Iyy * Izz - Iyz * Iyz;
  return {mx / Ixx, (Izz * my - Iyz * mz) / det, (Iyy * mz - Iyz * my) / det};
}

static Vec rhs(const Schedule& sch, double t, const Vec& L) {
  ++rhs_calls;
  double al, ar, dal, dar;
  sch.at(t, al, ar, dal, dar);
  const Vec w = omega(L, al, ar, dal, dar);
  return {L[1] * w[2] - L[2] * w[1], L[2] * w[0] - L[0] * w[2], L[0] * w[1] - L[1] * w[0]};
}

// Dormand-Prince 5(4) tableau.
static const double c2 = 1.0 / 5, c3 = 3.0 / 10, c4 = 4.0 / 5, c5 = 8.0 / 9;
static const double a21 = 1.0 / 5;
static const double a31 = 3.0 / 40, a32 = 9.0 / 40;
static const double a41 = 44.0 / 45, a42 = -56.0 / 15, a43 = 32.0 / 9;
static const double a51 = 19372.0 / 6561, a52 = -25360.0 / 2187, a53 = 64448.0 / 6561, a54 = -212.0 / 729;
static const double a61 = 9017.0 / 3168, a62 = -355.0 / 33, a63 = 46732.0 / 5247, a64 = 49.0 / 176, a65 = -5103.0 / 18656;
static const double b1 = 35.0 / 384, b3 = 500.0 / 1113, b4 = 125.0 / 192, b5 = -2187.0 / 6784, b6 = 11.0 / 84;
// error coefficients: b - bhat
static const double e1 = 71.0 / 57600, e3 = -71.0 / 16695, e4 = 71.0 / 1920, e5 = -17253.0 / 339200, e6 = 22.0 / 525,
                    e7 = -1.0 / 40;

static double rms(const Vec& v, const Vec& y, double rtol, double atol) {
  double s = 0;
  for (int i = 0; i < 3; ++i) { const double q = v[i] / (atol + rtol * std::abs(y[i])); s += q * q; }
  return std::sqrt(s / 3);
}

// Integrate dL/dt over [0, T] from L; returns L(T).
static Vec integrate(const Schedule& sch, Vec y, double T, double rtol, double atol) {
  if (T <= 0) return y;
  double t = 0;
  Vec k1 = rhs(sch, t, y);
  // Hairer's initial step (as in Hairer-Norsett-Wanner and scipy).
  double h;
  {
    const double d0 = rms(y, y, rtol, atol), d1 = rms(k1, y, rtol, atol);
    double h0 = (d0 < 1e-5 || d1 < 1e-5) ? 1e-6 : 0.01 * d0 / d1;
    h0 = std::min(h0, T);
    Vec y1;
    for (int i = 0; i < 3; ++i) y1[i] = y[i] + h0 * k1[i];
    const Vec f1 = rhs(sch, t + h0, y1);
    Vec df;
    for (int i = 0; i < 3; ++i) df[i] = (f1[i] - k1[i]) / h0;
    const double d2 = rms(df, y, rtol, atol);
    const double h1 = (d1 <= 1e-15 && d2 <= 1e-15) ? std::max(1e-6, h0 * 1e-3) : std::pow(0.01 / std::max(d1, d2), 0.2);
    h = std::min(100 * h0, h1);
  }
  bool rejected = false;
  Vec k2, k3, k4, k5, k6, k7, yt, yn, err;
  while (t < T) {
    if (t + h > T) h = T - t;
    for (int i = 0; i < 3; ++i) yt[i] = y[i] + h * a21 * k1[i];
    k2 = rhs(sch, t + c2 * h, yt);
    for (int i = 0; i < 3; ++i) yt[i] = y[i] + h * (a31 * k1[i] + a32 * k2[i]);
    k3 = rhs(sch, t + c3 * h, yt);
    for (int i = 0; i < 3; ++i) yt[i] = y[i] + h * (a41 * k1[i] + a42 * k2[i] + a43 * k3[i]);
    k4 = rhs(sch, t + c4 * h, yt);
    for (int i = 0; i < 3; ++i) yt[i] = y[i] + h * (a51 * k1[i] + a52 * k2[i] + a53 * k3[i] + a54 * k4[i]);
    k5 = rhs(sch, t + c5 * h, yt);
    for (int i = 0; i < 3; ++i) yt[i] = y[i] + h * (a61 * k1[i] + a62 * k2[i] + a63 * k3[i] + a64 * k4[i] + a65 * k5[i]);
    k6 = rhs(sch, t + h, yt);
    for (int i = 0; i < 3; ++i) yn[i] = y[i] + h * (b1 * k1[i] + b3 * k3[i] + b4 * k4[i] + b5 * k5[i] + b6 * k6[i]);
    k7 = rhs(sch, t + h, yn);
    double en = 0;
    for (int i = 0; i < 3; ++i) {
      err[i] = h * (e1 * k1[i] + e3 * k3[i] + e4 * k4[i] + e5 * k5[i] + e6 * k6[i] + e7 * k7[i]);
      const double q = err[i] / (atol + rtol * std::max(std::abs(y[i]), std::abs(yn[i])));
      en += q * q;
    }
    en = std::sqrt(en / 3);
    if (en <= 1) {
      const bool last = (t + h >= T);
      t = last ? T : t + h;
      y = yn;
      k1 = k7;  // FSAL
      double f = en == 0 ? 10.0 : std::min(10.0, 0.9 * std::pow(en, -0.2));
      if (rejected) f = std::min(f, 1.0);
      h *= f;
      rejected = false;
      if (last) break;
    } else {
      h *= std::max(0.2, 0.9 * std::pow(en, -0.2));
      rejected = true;
    }
  }
  return y;
}

static double energy_ud(const Vec& L) {  // E = L . I(UD)^-1 L / 2, UD = (pi, 0)
  const Vec w = omega(L, M_PI, 0.0, 0.0, 0.0);
  return 0.5 * (L[0] * w[0] + L[1] * w[1] + L[2] * w[2]);
}

int main() {
  double l, shape_time, rtol, atol;
  int repeat;
  std::size_t n;
  std::cin >> l;
  for (double& x : a) std::cin >> x;
  std::cin >> shape_time >> rtol >> atol >> repeat >> n;
  std::vector<double> taus(n), e5(n);
  for (double& t : taus) std::cin >> t;
  if (!std::cin) { std::fprintf(stderr, "plain_dopri: bad input\n"); return 2; }

  const Schedule lu{M_PI, 0.0, M_PI, M_PI, shape_time};  // left lowered, right up
  const Schedule du{0.0, 0.0, M_PI, M_PI, 0.0};          // rigid DU
  const Schedule hl{0.0, M_PI, M_PI, 0.0, shape_time};   // left raised, right lowered
  const Vec L3 = integrate(lu, Vec{0.0, l, 0.0}, shape_time, rtol, atol);

  double best = 1e300;
  long calls = 0, rest_calls = 0;
  for (int r = 0; r < std::max(1, repeat); ++r) {
    rhs_calls = 0;
    long in_rest = 0;
    const auto start = std::chrono::steady_clock::now();
    for (std::size_t k = 0; k < n; ++k) {
      const long before = rhs_calls;
      const Vec L4 = integrate(du, L3, taus[k], rtol, atol);
      in_rest += rhs_calls - before;
      const Vec L5 = integrate(hl, L4, shape_time, rtol, atol);
      e5[k] = energy_ud(L5);
    }
    const auto stop = std::chrono::steady_clock::now();
    best = std::min(best, std::chrono::duration<double, std::micro>(stop - start).count());
    calls = rhs_calls;
    rest_calls = in_rest;
  }
  std::printf("L3 %.17g %.17g %.17g\n", L3[0], L3[1], L3[2]);
  std::printf("time_us %.6f\n", best);
  std::printf("rhs_calls %ld %ld\n", calls, rest_calls);
  for (double e : e5) std::printf("%.17g\n", e);
  return 0;
}
