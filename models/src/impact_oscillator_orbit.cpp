// The period-one orbits of the impact oscillator in closed form (mechanical_model.hpp): the
// derivation is docs/impact_oscillator_orbit.md. The reduction gives a quadratic in the impact
// velocity V; each root fixes the impact phase. Admissibility is checked on the exact flight:
// an interval is discarded only when a Taylor bound proves x < sigma on it, so no crossing of
// the stop inside the period is missed.
#include <cmath>
#include <optional>
#include <vector>

#include "hysim/models/mechanical_model.hpp"

namespace hysim::models {

namespace {

constexpr double kPi = 3.14159265358979323846264338327950288;

// Free flight of x'' + x = cos(w t) started at local phase t0 with (x0, v0):
//   x(t0+s) = P cos s + Q sin s + a cos(w (t0+s)),
//   P = x0 - a cos(w t0), Q = v0 + a w sin(w t0), a = 1/(1-w^2).
// f(s) = x(t0+s) - sigma written without cancellation for small s.
struct Flight {
  double w, a, sigma, t0, x0, v0, P, Q, M2, M4;
  Flight(double w_, double sigma_, double t0_, double x0_, double v0_)
      : w(w_), a(1.0 / (1.0 - w_ * w_)), sigma(sigma_), t0(t0_), x0(x0_),
        v0(v0_) {
    P = x0 - a * std::cos(w * t0);
    Q = v0 + a * w * std::sin(w * t0);
    const double R = std::hypot(P, Q);
    M2 = R + std::fabs(a) * w * w;          // sup |x''|
    M4 = R + std::fabs(a) * w * w * w * w;  // sup |x''''|
  }
  double f(double s) const {  // x(t0+s) - sigma
    const double sh = std::sin(0.5 * s), swh = std::sin(0.5 * w * s);
    return (x0 - sigma) - 2.0 * P * sh * sh + Q * std::sin(s) -
           2.0 * a * std::sin(w * t0 + 0.5 * w * s) * swh;
  }
  double v(double s) const {  // x'(t0+s)
    const double sh = std::sin(0.5 * s), swh = std::sin(0.5 * w * s);
    return v0 - P * std::sin(s) - 2.0 * Q * sh * sh -
           2.0 * a * w * std::cos(w * t0 + 0.5 * w * s) * swh;
  }
  double acc(double s) const {  // x''(t0+s)
    return -(P * std::cos(s) + Q * std::sin(s)) -
           a * w * w * std::cos(w * (t0 + s));
  }
};

// Root of f in [l, r] when f(l) < 0 <= f(r) and f' > 0 on [l, r]:
// safeguarded Newton, converged to ~1 ulp.
double refine_root(const Flight& F, double l, double r) {
  double s = 0.5 * (l + r);
  for (int it = 0; it < 200; ++it) {
    const double fs = F.f(s);
    if (fs == 0.0) return s;
    if (fs < 0) l = s; else r = s;
    double sn = s - fs / F.v(s);
    if (!(sn > l && sn < r)) sn = 0.5 * (l + r);
    if (std::fabs(sn - s) <= 1e-16 * (1.0 + std::fabs(s)) ||
        r - l <= 2e-16 * (1.0 + std::fabs(s)))
      return sn;
    s = sn;
  }
  return s;
}

// Earliest s in (l, r] with f(s) >= 0, given f(l) <= 0 (l itself excluded).
// Rigorous up to rounding: an interval is discarded only if the Taylor bound
//   f(l+h) <= f(l) + f'(l) h + M2 h^2 / 2 < 0   (max of a convex quadratic
// is at an end point) holds; a root is refined only on an interval where
//   f' >= f'(l) - M2 h > 0   (monotone, hence unique root).
std::optional<double> search(const Flight& F, double l, double r,
                                    double fl, double vl, int depth = 0) {
  const double h = r - l;
  if (fl + vl * h + 0.5 * F.M2 * h * h < 0) return std::nullopt;
  const double fr = F.f(r);
  if (vl - F.M2 * h > 0) {
    if (fr >= 0) return refine_root(F, l, r);
    return std::nullopt;
  }
  if (h < 1e-13 || depth > 200) {  // unresolvable (exact grazing): contact
    if (fr >= -1e-15 || fl >= -1e-15) return r;
    return std::nullopt;
  }
  const double m = l + 0.5 * h;
  if (auto s = search(F, l, m, fl, vl, depth + 1)) return s;
  const double fm = F.f(m);
  if (fm >= 0) return m;
  return search(F, m, r, fm, F.v(m), depth + 1);
}

// First contact time s in (s_lo, s_hi] of the flight (f(s_lo) <= 0).
std::optional<double> first_contact(const Flight& F, double s_lo,
                                           double s_hi, double chunk = 0.25) {
  double l = s_lo, fl = F.f(s_lo), vl = F.v(s_lo);
  if (s_lo == 0.0) fl = F.x0 - F.sigma;  // exact start value
  while (l < s_hi) {
    const double r = (s_hi - l > chunk) ? l + chunk : s_hi;
    if (auto s = search(F, l, r, fl, vl)) return s;
    l = r;
    fl = F.f(l);
    vl = F.v(l);
    if (fl >= 0) return l;
  }
  return std::nullopt;
}

}  // namespace

// All period-one orbits (both roots of the quadratic in V).  Empty if
// omega is 1 or 1/n (T a multiple of 2 pi) or if no real root exists.
std::vector<ImpactOscillatorOrbit> impact_oscillator_period_one_orbits(const ImpactOscillatorParameters& parameters) {
  const double omega = parameters.omega, r = parameters.r, sigma = parameters.sigma;
    std::vector<ImpactOscillatorOrbit> out;
  if (!(omega > 0) || omega == 1.0) return out;
  const double a = 1.0 / (1.0 - omega * omega);
  const double T = 2.0 * kPi / omega;
  const double sh = std::sin(kPi / omega), ch = std::cos(kPi / omega);
  if (std::fabs(sh) < 1e-14) return out;  // omega = 1/n: only V = 0
  const double k = ch / sh;  // cot(T/2)
  // alpha V^2 + beta V + gamma = 0
  const double p = 0.5 * (1.0 + r) * k, q = 0.5 * (1.0 - r) / omega;
  const double alpha = p * p + q * q;
  const double beta = 2.0 * sigma * p;
  const double gamma = sigma * sigma - a * a;
  const double disc = 4.0 * alpha * a * a - 4.0 * sigma * sigma * q * q;
  if (disc < 0) return out;
  const double sq = std::sqrt(disc);
  double roots[2];
  if (beta == 0.0) {
    roots[0] = sq / (2.0 * alpha);
    roots[1] = -roots[0];
  } else {  // cancellation-free quadratic formula
    const double qq = -0.5 * (beta + std::copysign(sq, beta));
    roots[0] = qq / alpha;
    roots[1] = gamma / qq;
    if (roots[1] > roots[0]) { const double t = roots[0]; roots[0] = roots[1]; roots[1] = t; }
  }
  const int nroots = (disc == 0.0) ? 1 : 2;
  const double cT = std::cos(T), sT = std::sin(T);
  for (int i = 0; i < nroots; ++i) {
    ImpactOscillatorOrbit o;
    o.V = roots[i];
    const double cphi = (sigma + p * o.V) / a;  // cos(omega t*)
    const double sphi = -q * o.V / a;           // sin(omega t*)
    double phi = std::atan2(sphi, cphi);
    if (phi < 0) phi += 2.0 * kPi;
    o.phase = phi / omega;
    if (o.phase >= T) o.phase -= T;
    o.accel = cphi - sigma;
    // Impact-map Jacobian on (t, u = post-impact velocity): det = r^2,
    // trace = -2 r cos T + (1+r) g sin T / V, g = cos(omega t*) - sigma.
    o.det = r * r;
    o.trace = -2.0 * r * cT + (1.0 + r) * o.accel * sT / o.V;
    const double d = o.trace * o.trace - 4.0 * o.det;
    if (d >= 0) {
      const double s = std::sqrt(d);
      const double l1 = 0.5 * (o.trace + std::copysign(s, o.trace));
      o.mult_re[0] = l1;
      o.mult_re[1] = (l1 != 0.0) ? o.det / l1 : 0.0;
    } else {
      o.mult_re[0] = o.mult_re[1] = 0.5 * o.trace;
      o.mult_im[0] = 0.5 * std::sqrt(-d);
      o.mult_im[1] = -o.mult_im[0];
    }
    const bool lin_stable =
        std::hypot(o.mult_re[0], o.mult_im[0]) < 1.0 &&
        std::hypot(o.mult_re[1], o.mult_im[1]) < 1.0;
    // Admissibility.
    bool adm = o.V > 0;
    if (adm && r == 0.0 && o.accel >= 0) adm = false;  // mass would stick
    if (adm) {
      Flight F(omega, sigma, o.phase, sigma, -r * o.V);
      // r == 0: f(0) = f'(0) = 0, f''(0) = g < 0 and |f'''| <= M3, so f < 0
      // on (0, delta] with delta = |g| / (2 M3); start the search there.
      const double M3 = std::hypot(F.P, F.Q) + std::fabs(a) * omega * omega * omega;
      const double s_start = (r == 0.0) ? 0.5 * std::fabs(o.accel) / M3 : 0.0;
      const auto s = first_contact(F, s_start, T + 0.25 * T);
      o.first_return = s ? *s : T + 0.25 * T;
      if (!s || std::fabs(*s - T) > 1e-9 * T) adm = false;
      // interior local maxima of x - sigma (sign changes of v from + to -)
      const int N = 4096;
      double best = -INFINITY;
      bool found = false;
      double s0 = 0.0, v0 = F.v(0.0);
      for (int j = 1; j <= N; ++j) {
        const double s1 = T * j / N, v1 = F.v(s1);
        if (v0 > 0 && v1 <= 0 && j < N) {
          double lo = s0, hi = s1;
          for (int it = 0; it < 100 && hi - lo > 1e-15; ++it) {
            const double m = 0.5 * (lo + hi);
            if (F.v(m) > 0) lo = m; else hi = m;
          }
          const double fm = F.f(0.5 * (lo + hi));
          if (!found || fm > best) best = fm;
          found = true;
        }
        s0 = s1; v0 = v1;
      }
      if (found) {
        o.interior_max = best;
        if (best >= 0) adm = false;
      }
    }
    o.admissible = adm;
    o.stable = adm && lin_stable;
    out.push_back(o);
  }
  return out;
}

}  // namespace hysim::models
