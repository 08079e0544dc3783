// Every kind of locus plot from the C++ API (locus::plots), drawn for loops whose data is
// computed here from closed forms (and, for the delayed loop, TransferFunction's frequency
// response), so the pictures do not depend on the analyses. (The README's images are drawn by
// the locus command from examples/: examples/gallery.sh.)
//
//   locus_plots_gallery DIR [png|svg]    writes DIR/{bode,nyquist,nichols,rlocus,time}.png
#include <algorithm>
#include <cmath>
#include <complex>
#include <cstdio>
#include <exception>
#include <numbers>
#include <string>
#include <vector>

#include "locus/core/error.hpp"
#include "locus/core/transfer_function.hpp"
#include "locus/plots/plots.hpp"

namespace {

using C = std::complex<double>;
using locus::plots::AxisRange;
constexpr double kPi = std::numbers::pi;
constexpr double kDeg = 180.0 / kPi;

std::vector<double> LogSpace(double a, double b, int n) {
  std::vector<double> w;
  for (int i = 0; i < n; ++i) w.push_back(std::pow(10.0, a + (b - a) * i / (n - 1)));
  return w;
}

/// L(s) = e^{-0.1 s} / (s (s + 1) (0.5 s + 1)): magnitude, phase unwrapped by continuity
/// (-90 deg at w -> 0), and both crossovers found by bisection.
struct DelayedLoop {
  locus::TransferFunction tf{locus::Polynomial::FromAscending({1.0}),
                             locus::Polynomial::FromAscending({0.0, 1.0, 1.5, 0.5}), 0.1};
  double PhaseDeg(double w) const {  // closed form: each factor's phase, plus the delay's
    return -90.0 - (std::atan(w) + std::atan(0.5 * w)) * kDeg - 0.1 * w * kDeg;
  }
  double MagnitudeDb(double w) const {
    return 20.0 * std::log10(std::abs(tf.FrequencyResponse(w)));
  }
  template <class F>
  static double Bisect(F f, double lo, double hi) {
    for (int i = 0; i < 200; ++i) {
      const double mid = std::sqrt(lo * hi);
      ((f(lo) > 0) == (f(mid) > 0) ? lo : hi) = mid;
    }
    return std::sqrt(lo * hi);
  }
};

/// Root locus of K / (s (s + 1) (s + 2)): with s = t - 1 the characteristic polynomial is
/// t^3 - t + K, solved by Cardano's formula.
locus::plots::RootLocusPlot ThreePoleLocus() {
  locus::plots::RootLocusPlot p;
  p.branches.resize(3);
  const double k_break = 2.0 / (3.0 * std::sqrt(3.0));
  const C omega3 = std::polar(1.0, 2.0 * kPi / 3.0);
  for (int i = 0; i <= 800; ++i) {
    const double k = i == 0 ? 0.0 : std::pow(10.0, -3.0 + 6.0 * i / 800.0);
    const C u = std::pow(C(-k / 2.0, 0.0) + std::sqrt(C(k * k / 4.0 - 1.0 / 27.0, 0.0)), 1.0 / 3.0);
    std::vector<C> s;
    for (int j = 0; j < 3; ++j) {
      const C uj = u * std::pow(omega3, j);
      s.push_back(k == 0.0 ? C(-j, 0.0) : uj + 1.0 / (3.0 * uj) - 1.0);
    }
    std::sort(s.begin(), s.end(), [](C a, C b) { return a.real() < b.real(); });
    C upper = s[2], lower = s[1];
    if (k > k_break) {
      upper = s[1].imag() > s[2].imag() ? s[1] : s[2];
      lower = std::conj(upper);
    } else {
      upper = C(s[2].real(), 0.0);
      lower = C(s[1].real(), 0.0);
    }
    p.branches[0].s.push_back(upper);
    p.branches[1].s.push_back(lower);
    p.branches[2].s.push_back(C(s[0].real(), 0.0));
    for (auto& b : p.branches) b.gain.push_back(k);
  }
  p.open_loop_poles = {0.0, -1.0, -2.0};
  p.asymptotes = locus::plots::RootLocusAsymptotes{-1.0, {60.0, 180.0, 300.0}};
  p.breakaway_points = {{C(-1.0 + 1.0 / std::sqrt(3.0), 0.0), k_break}};
  p.axis_crossings = {{std::sqrt(2.0), 6.0}};
  // Closed-loop poles at K = 1: t^3 - t + 1 = 0 (t = -1.3247..., and a complex pair).
  const double r = -1.3247179572447460;
  const C disc = std::sqrt(C(4.0 - 3.0 * r * r, 0.0));
  p.closed_loop_poles = {{1.0, {r - 1.0, (-r + disc) / 2.0 - 1.0, (-r - disc) / 2.0 - 1.0}}};
  p.damping_ratios = {0.3, 0.5, 0.707};
  p.natural_frequencies_rad_s = {1.0, 2.0, 3.0};
  p.title = "Root locus of K / (s (s+1) (s+2))";
  return p;
}

/// Unit-step response of K / (s^3 + 3 s^2 + 2 s + K) at K = 1 from its residues:
/// y(t) = 1 + sum_i K exp(p_i t) / (p_i D'(p_i)), D' = 3 s^2 + 6 s + 2; the rate is dy/dt.
locus::plots::TimePlot StepResponse() {
  const double r = -1.3247179572447460;
  const C disc = std::sqrt(C(4.0 - 3.0 * r * r, 0.0));
  const std::vector<C> poles = {r - 1.0, (-r + disc) / 2.0 - 1.0, (-r - disc) / 2.0 - 1.0};
  locus::plots::TimeSignal y{"Pitch attitude θ", "deg", {}, {}};
  locus::plots::TimeSignal q{"Pitch rate q", "deg/s", {}, {}};
  for (int i = 0; i <= 600; ++i) {
    const double t = 20.0 * i / 600.0;
    C value = 1.0, rate = 0.0;
    for (const C p : poles) {
      const C residue = 1.0 / (p * (3.0 * p * p + 6.0 * p + 2.0));
      value += residue * std::exp(p * t);
      rate += residue * p * std::exp(p * t);
    }
    y.time_s.push_back(t);
    y.value.push_back(value.real());
    q.time_s.push_back(t);
    q.value.push_back(rate.real());
  }
  locus::plots::TimePlot plot;
  plot.signals = {y, q};
  plot.y_label = "Attitude";
  plot.y2_label = "Rate";
  plot.title = "Response to a 1° attitude command, K = 1";
  return plot;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: %s DIR [png|svg]\n", argv[0]);
    return 2;
  }
  const std::string dir = argv[1];
  const std::string ext = argc > 2 ? argv[2] : "png";
  try {
    DelayedLoop loop;
    const auto omega = LogSpace(-2, 2, 600);

    locus::plots::BodePlot bode;
    bode.omega_rad_s = omega;
    for (const double w : omega) {
      bode.magnitude_db.push_back(loop.MagnitudeDb(w));
      bode.phase_deg.push_back(loop.PhaseDeg(w));
    }
    const double w_gc =
        DelayedLoop::Bisect([&](double w) { return loop.MagnitudeDb(w); }, 0.01, 100.0);
    const double w_pc =
        DelayedLoop::Bisect([&](double w) { return loop.PhaseDeg(w) + 180.0; }, 0.01, 100.0);
    bode.gain_crossovers = {{w_gc, loop.PhaseDeg(w_gc) + 180.0, -180.0}};
    bode.phase_crossovers = {{w_pc, -loop.MagnitudeDb(w_pc), -180.0}};
    bode.title = "L(s) = exp(−0.1 s) / (s (s + 1) (0.5 s + 1))";
    locus::plots::Render(bode, dir + "/bode." + ext);

    locus::plots::NyquistPlot nyquist;
    nyquist.omega_rad_s = omega;
    for (const double w : omega) nyquist.response.push_back(loop.tf.FrequencyResponse(w));
    nyquist.title = bode.title;
    locus::plots::Render(nyquist, dir + "/nyquist." + ext);

    locus::plots::NicholsPlot nichols;
    nichols.omega_rad_s = omega;
    nichols.phase_deg = bode.phase_deg;
    nichols.magnitude_db = bode.magnitude_db;
    nichols.m_circles_db = locus::plots::DefaultMCirclesDb();
    nichols.title = bode.title;
    locus::plots::Render(nichols, dir + "/nichols." + ext);

    locus::plots::Render(ThreePoleLocus(), dir + "/rlocus." + ext);
    locus::plots::Render(StepResponse(), dir + "/time." + ext);
  } catch (const locus::InputError& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "failure: %s\n", e.what());
    return 1;
  }
  return 0;
}
