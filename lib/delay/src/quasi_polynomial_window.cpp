// Roots of D + K N e^(-sT) in a rectangle: the argument-principle count, the QPmR-style search and
// the boundary crossings (quasi_polynomial_window.hpp).
#include "locus/delay/quasi_polynomial_window.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <numbers>

#include "locus/core/error.hpp"
#include "locus/core/format.hpp"

namespace locus {
namespace {

constexpr double kEpsilon = std::numeric_limits<double>::epsilon();
constexpr double kPi = std::numbers::pi;

void RequireValid(const SPlaneWindow& w) {
  std::string why;
  if (!w.IsValid(&why)) throw InputError({.input = "window", .text = w.ToString()}, why);
}

/// The corners, counterclockwise from (re_min, im_min); edge e runs from corner e to e + 1.
std::array<Complex, 5> Corners(const SPlaneWindow& w) {
  return {Complex(w.re_min, w.im_min), Complex(w.re_max, w.im_min), Complex(w.re_max, w.im_max),
          Complex(w.re_min, w.im_max), Complex(w.re_min, w.im_min)};
}

/// The absolute-coefficient bounds of dF/ds (see the file comment).
struct SlopeBound {
  Polynomial dden, dnum, num;
  double delay = 0.0;
  explicit SlopeBound(const QuasiPolynomial& q)
      : dden(q.Den().Derivative()), dnum(q.Num().Derivative()), num(q.Num()), delay(q.Delay()) {}
  /// A bound of |dF/ds| on the segment [a, b].
  double On(Complex a, Complex b, double gain) const {
    const double r = std::max(std::abs(a), std::abs(b));
    const double smin = std::min(a.real(), b.real());
    return dden.AbsSum(r) +
           std::abs(gain) * std::exp(-delay * smin) * (dnum.AbsSum(r) + delay * num.AbsSum(r));
  }
};

/// F at z and whether it is safely away from zero (a root within rounding of z otherwise).
struct Sample {
  Complex f;
  bool clear = false;
};
Sample SampleAt(const QuasiPolynomial& q, Complex z, double gain) {
  const QuasiPolynomialValue v = q.Evaluate(z, gain);
  const Complex term = gain * v.f_k;
  const double scale = std::abs(v.f - term) + std::abs(term);
  Sample s;
  s.f = v.f;
  s.clear =
      std::isfinite(std::abs(v.f)) && std::abs(v.f) > tol::kWindowBoundaryRoot * kEpsilon * scale;
  return s;
}

/// Distance from p to the segment [a, b].
double DistanceToSegment(Complex p, Complex a, Complex b) {
  const Complex d = b - a;
  const double len2 = std::norm(d);
  double t = len2 > 0.0 ? ((p - a) * std::conj(d)).real() / len2 : 0.0;
  t = std::clamp(t, 0.0, 1.0);
  return std::abs(p - (a + t * d));
}

bool SameRoot(Complex a, Complex b, double size) {
  return std::abs(a - b) <= tol::kWindowDistinct * std::max({std::abs(a), std::abs(b), size});
}

}  // namespace

bool SPlaneWindow::IsValid(std::string* why) const {
  if (!std::isfinite(re_min) || !std::isfinite(re_max) || !std::isfinite(im_min) ||
      !std::isfinite(im_max)) {
    if (why) *why = "the window's limits must be finite";
    return false;
  }
  if (!(re_min < re_max) || !(im_min < im_max)) {
    if (why) *why = "the window needs RE_MIN < RE_MAX and IM_MIN < IM_MAX";
    return false;
  }
  return true;
}

bool SPlaneWindow::Contains(Complex s, double slack) const {
  return s.real() >= re_min - slack && s.real() <= re_max + slack && s.imag() >= im_min - slack &&
         s.imag() <= im_max + slack;
}

double SPlaneWindow::Size() const {
  return std::max(re_max - re_min, im_max - im_min);
}

std::string SPlaneWindow::ToString() const {
  return locus::Format(re_min) + ":" + locus::Format(re_max) + "," + locus::Format(im_min) + ":" +
         locus::Format(im_max);
}

const char* WindowEdgeName(WindowEdge e) {
  switch (e) {
    case WindowEdge::kBottom:
      return "bottom";
    case WindowEdge::kRight:
      return "right";
    case WindowEdge::kTop:
      return "top";
    case WindowEdge::kLeft:
      break;
  }
  return "left";
}

WindowCount CountRootsInWindow(const QuasiPolynomial& q, double gain, const SPlaneWindow& window,
                               long max_evaluations) {
  RequireValid(window);
  if (max_evaluations <= 0) max_evaluations = tol::kWindowMaxEvaluations;
  const SlopeBound bound(q);
  const std::array<Complex, 5> c = Corners(window);
  WindowCount out;
  double phase = 0.0;
  for (int e = 0; e < 4; ++e) {
    const Complex a = c[static_cast<std::size_t>(e)];
    const Complex b = c[static_cast<std::size_t>(e + 1)];
    const double length = std::abs(b - a);
    const Complex u = (b - a) / length;
    double t = 0.0;
    Complex za = a;
    Sample sa = SampleAt(q, za, gain);
    ++out.evaluations;
    double h_try = length / 8.0;
    while (true) {
      if (!sa.clear) {
        out.why = "F(s, " + locus::Format(gain) +
                  ") vanishes within rounding at s = " + locus::Format(za) + " on the window's " +
                  WindowEdgeName(static_cast<WindowEdge>(e)) + " edge";
        return out;
      }
      if (out.evaluations >= max_evaluations) {
        out.why = "the boundary walk reached its bound of " + std::to_string(max_evaluations) +
                  " evaluations";
        return out;
      }
      const bool last_try = t + h_try >= length;
      double h = last_try ? length - t : h_try;
      const double m = bound.On(za, last_try ? b : za + u * h, gain);
      bool last = last_try;
      if (!(h * m <= 0.5 * std::abs(sa.f))) {
        h = 0.5 * std::abs(sa.f) / m;
        last = false;
      }
      if (!(h > 0.0)) {
        out.why = "the bound of dF/ds is not finite near s = " + locus::Format(za);
        return out;
      }
      const Complex zb = last ? b : za + u * h;
      const Sample sb = SampleAt(q, zb, gain);
      ++out.evaluations;
      phase += std::arg(sb.f / sa.f);
      za = zb;
      sa = sb;
      if (last) break;
      t += h;
      h_try = 2.0 * h;
    }
  }
  const double turns = phase / (2.0 * kPi);
  const double rounded = std::round(turns);
  if (std::abs(turns - rounded) > 0.25 || rounded < 0.0) {
    out.why = "the winding number " + locus::Format(turns) + " is not a whole number >= 0";
    return out;
  }
  out.ok = true;
  out.count = static_cast<int>(rounded);
  return out;
}

WindowRoots QuasiPolynomialRootsInWindow(const QuasiPolynomial& q, double gain,
                                         const SPlaneWindow& window,
                                         std::span<const Complex> seeds) {
  RequireValid(window);
  WindowRoots out;
  const double size = window.Size();
  std::vector<Complex> distinct;
  auto add = [&](Complex start) {
    const QuasiPolynomialRootResult r = QuasiPolynomialRoot(q, gain, start);
    if (!r.converged || !window.Contains(r.s)) return;
    for (Complex d : distinct)
      if (SameRoot(d, r.s, size)) return;
    distinct.push_back(r.s);
  };
  for (Complex s : seeds) add(s);
  const WindowCount count = CountRootsInWindow(q, gain, window);
  out.evaluations = count.evaluations;
  out.count = count.ok ? count.count : -1;
  if (!count.ok) out.why = count.why;
  std::vector<int> multiplicity;
  auto total = [&] {
    multiplicity.assign(distinct.size(), 1);
    int sum = 0;
    for (std::size_t i = 0; i < distinct.size(); ++i) {
      double rho = 1e-3 * std::max(std::abs(distinct[i]), size);
      for (std::size_t j = 0; j < distinct.size(); ++j)
        if (j != i) rho = std::min(rho, 0.3 * std::abs(distinct[i] - distinct[j]));
      const SPlaneWindow square{distinct[i].real() - rho, distinct[i].real() + rho,
                                distinct[i].imag() - rho, distinct[i].imag() + rho};
      const WindowCount m = CountRootsInWindow(q, gain, square, 200000);
      out.evaluations += m.evaluations;
      if (m.ok && m.count >= 1) multiplicity[i] = m.count;
      sum += multiplicity[i];
    }
    return sum;
  };
  bool done = count.ok && static_cast<int>(distinct.size()) == count.count;
  if (done) multiplicity.assign(distinct.size(), 1);
  for (int level = 0; level <= tol::kWindowGridRefinements && !done; ++level) {
    const double cells = static_cast<double>(tol::kWindowGridCells) * std::ldexp(1.0, level);
    double dx = size / cells;
    if (q.Delay() > 0.0) dx = std::min(dx, kPi / (4.0 * q.Delay()) / std::ldexp(1.0, level));
    const double width = window.re_max - window.re_min;
    const double height = window.im_max - window.im_min;
    const double max_nodes = 1e6;
    if ((width / dx + 1.0) * (height / dx + 1.0) > max_nodes)
      dx = std::sqrt(width * height / max_nodes) * 1.01;
    const int nx = std::max(1, static_cast<int>(std::ceil(width / dx)));
    const int ny = std::max(1, static_cast<int>(std::ceil(height / dx)));
    const double hx = width / nx;
    const double hy = height / ny;
    std::vector<Complex> f(static_cast<std::size_t>(nx + 1) * static_cast<std::size_t>(ny + 1));
    auto at = [&](int i, int j) -> Complex& {
      return f[static_cast<std::size_t>(j) * static_cast<std::size_t>(nx + 1) +
               static_cast<std::size_t>(i)];
    };
    for (int j = 0; j <= ny; ++j)
      for (int i = 0; i <= nx; ++i)
        at(i, j) = q.Evaluate(Complex(window.re_min + i * hx, window.im_min + j * hy), gain).f;
    out.evaluations += static_cast<long>(f.size());
    for (int j = 0; j < ny; ++j) {
      for (int i = 0; i < nx; ++i) {
        const std::array<Complex, 4> v = {at(i, j), at(i + 1, j), at(i, j + 1), at(i + 1, j + 1)};
        bool re_pos = false, re_neg = false, im_pos = false, im_neg = false;
        for (Complex z : v) {
          re_pos |= z.real() >= 0.0;
          re_neg |= z.real() <= 0.0;
          im_pos |= z.imag() >= 0.0;
          im_neg |= z.imag() <= 0.0;
        }
        if (re_pos && re_neg && im_pos && im_neg)
          add(Complex(window.re_min + (i + 0.5) * hx, window.im_min + (j + 0.5) * hy));
      }
    }
    if (!count.ok) continue;
    const int sum = static_cast<int>(distinct.size()) == count.count ? count.count : total();
    if (static_cast<int>(distinct.size()) == count.count) multiplicity.assign(distinct.size(), 1);
    done = sum == count.count;
  }
  if (multiplicity.size() != distinct.size()) multiplicity.assign(distinct.size(), 1);
  std::vector<std::size_t> order(distinct.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    if (distinct[a].real() != distinct[b].real()) return distinct[a].real() < distinct[b].real();
    return distinct[a].imag() < distinct[b].imag();
  });
  for (std::size_t i : order)
    for (int m = 0; m < multiplicity[i]; ++m) out.roots.push_back(distinct[i]);
  out.certified = done && count.ok;
  if (count.ok && !done) {
    out.why = "found " + std::to_string(out.roots.size()) + " of the " +
              std::to_string(count.count) + " roots the boundary count gives";
  }
  return out;
}

std::vector<WindowCrossing> WindowBoundaryCrossings(const QuasiPolynomial& q,
                                                    const SPlaneWindow& window,
                                                    std::span<const Complex> poles,
                                                    std::span<const Complex> zeros, bool negative) {
  RequireValid(window);
  const double size = window.Size();
  const std::array<Complex, 5> c = Corners(window);
  const double delay = q.Delay();
  for (int e = 0; e < 4; ++e) {
    for (int which = 0; which < 2; ++which) {
      for (Complex r : which == 0 ? poles : zeros) {
        const Complex a = c[static_cast<std::size_t>(e)];
        const Complex b = c[static_cast<std::size_t>(e + 1)];
        if (DistanceToSegment(r, a, b) <= 1e-12 * std::max(size, std::abs(r))) {
          throw InputError({.input = "window", .text = window.ToString()},
                           std::string("the ") + (which == 0 ? "pole " : "zero ") +
                               locus::Format(r) + " lies on the window's " +
                               WindowEdgeName(static_cast<WindowEdge>(e)) + " edge: move the edge");
        }
      }
    }
  }
  const double level0 = negative ? kPi : 0.0;
  const double sign = negative ? -1.0 : 1.0;
  auto phase_bound = [&](Complex a, Complex b, Complex u) {
    double l = delay * std::abs(u.imag());
    for (Complex p : poles) l += 1.0 / DistanceToSegment(p, a, b);
    for (Complex z : zeros) l += 1.0 / DistanceToSegment(z, a, b);
    return l;
  };
  // The phase increment of h = -D e^(sT) / N from a to b (exact when below pi per factor).
  auto increment = [&](Complex a, Complex b) {
    double d = std::arg(q.Den().Evaluate(b) / q.Den().Evaluate(a)) + delay * (b.imag() - a.imag());
    if (q.Num().Degree() > 0) d -= std::arg(q.Num().Evaluate(b) / q.Num().Evaluate(a));
    return d;
  };
  auto h_of = [&](Complex s) {
    return -q.Den().Evaluate(s) * std::exp(s * delay) / q.Num().Evaluate(s);
  };
  std::vector<WindowCrossing> out;
  for (int e = 0; e < 4; ++e) {
    const Complex a = c[static_cast<std::size_t>(e)];
    const Complex b = c[static_cast<std::size_t>(e + 1)];
    const double length = std::abs(b - a);
    const Complex u = (b - a) / length;
    const Complex normal = std::array<Complex, 4>{Complex(0, -1), Complex(1, 0), Complex(0, 1),
                                                  Complex(-1, 0)}[static_cast<std::size_t>(e)];
    const bool horizontal = e == 0 || e == 2;
    double t = 0.0;
    double phase = std::arg(-q.Den().Evaluate(a) / q.Num().Evaluate(a)) + delay * a.imag();
    double h_try = length / 8.0;
    long steps = 0;
    while (t < length && steps < tol::kWindowMaxEvaluations) {
      ++steps;
      const Complex za = a + u * t;
      double h = std::min(h_try, length - t);
      const double l = phase_bound(za, za + u * h, u);
      if (h * l > tol::kWindowPhaseStep) h = tol::kWindowPhaseStep / l;
      const bool last = t + h >= length;
      const double tb = last ? length : t + h;
      const Complex zb = last ? b : a + u * tb;
      const double next = phase + increment(za, zb);
      const double ka = std::floor((phase - level0) / (2.0 * kPi));
      const double kb = std::floor((next - level0) / (2.0 * kPi));
      if (ka != kb) {
        const double level = level0 + 2.0 * kPi * std::max(ka, kb);
        double lo = t, hi = tb;
        const double g_lo = phase - level;
        for (int it = 0; it < 200 && hi - lo > 0.0; ++it) {
          const double mid = 0.5 * (lo + hi);
          if (mid <= lo || mid >= hi) break;
          const double gm = phase + increment(za, a + u * mid) - level;
          if ((gm < 0.0) == (g_lo < 0.0))
            lo = mid;
          else
            hi = mid;
        }
        Complex s = a + u * (0.5 * (lo + hi));
        double k = sign * std::abs(h_of(s));
        const QuasiPolynomialRootResult r =
            horizontal ? QuasiPolynomialRootAtFrequency(q, s.imag(), s.real(), k)
                       : QuasiPolynomialRootAtAbscissa(q, s.real(), s.imag(), k);
        if (r.converged && std::abs(r.s - s) <= 1e-6 * size && r.gain * sign > 0.0) {
          s = r.s;
          k = r.gain;
        }
        if (std::isfinite(k) && k * sign > 0.0) {
          const QuasiPolynomialValue v = q.Evaluate(s, k);
          double outward = (-v.f_k / v.f_s * std::conj(normal)).real();
          if (negative) outward = -outward;
          bool duplicate = false;
          for (const WindowCrossing& x : out) duplicate |= std::abs(x.s - s) <= 1e-12 * size;
          if (!duplicate)
            out.push_back(
                {.s = s, .gain = k, .edge = static_cast<WindowEdge>(e), .entering = outward < 0.0});
        }
      }
      phase = next;
      t = tb;
      h_try = 2.0 * h;
    }
  }
  std::sort(out.begin(), out.end(), [](const WindowCrossing& x, const WindowCrossing& y) {
    return std::abs(x.gain) < std::abs(y.gain);
  });
  return out;
}

}  // namespace locus
