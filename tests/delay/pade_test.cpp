// Pade approximants against independent values: exact rationals, the closed form of the
// coefficients evaluated with factorials, the defining series property, 50-digit mpmath poles,
// zeros and bands (tests/data/pade_reference.py), and the phase error evaluated directly from
// the approximant with std::exp.
#include "locus/delay/pade.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <complex>
#include <fstream>
#include <limits>
#include <map>
#include <numbers>
#include <sstream>
#include <string>
#include <vector>

#include "locus/core/error.hpp"
#include "locus/delay/tolerances.hpp"

namespace locus {
namespace {

using LongComplex = std::complex<long double>;
constexpr double kEps = std::numeric_limits<double>::epsilon();
constexpr long double kPi = std::numbers::pi_v<long double>;

#if defined(__SIZEOF_FLOAT128__)
__extension__ typedef __float128 Wide;
constexpr int kWideMaxOrder = 40;  // the band-edge checks below run up to here
#else
typedef long double Wide;
constexpr int kWideMaxOrder = 20;
#endif

// ---- reference data ------------------------------------------------------------------------

struct Key {
  int m;
  int n;
  std::string kind;
  bool operator<(const Key& o) const { return std::tie(m, n, kind) < std::tie(o.m, o.n, o.kind); }
};

std::vector<std::vector<std::string>> ReadCsv(const std::string& name) {
  std::ifstream in(std::string(LOCUS_TEST_DATA_DIR) + "/" + name);
  EXPECT_TRUE(in.good()) << "cannot open " << name;
  std::vector<std::vector<std::string>> rows;
  std::string line;
  std::getline(in, line);  // header
  while (std::getline(in, line)) {
    std::vector<std::string> cells;
    std::stringstream ss(line);
    std::string cell;
    while (std::getline(ss, cell, ',')) cells.push_back(cell);
    rows.push_back(cells);
  }
  return rows;
}

const std::map<Key, std::vector<LongComplex>>& ReferenceRoots() {
  static const auto* roots = [] {
    auto* out = new std::map<Key, std::vector<LongComplex>>;
    for (const auto& r : ReadCsv("pade_poles.csv")) {
      (*out)[{std::stoi(r[0]), std::stoi(r[1]), r[2]}].emplace_back(std::stold(r[4]),
                                                                    std::stold(r[5]));
    }
    return out;
  }();
  return *roots;
}

// Largest relative distance from a reference root to the computed root matched to it; each
// computed root is used once (nearest unused), and the counts must agree.
double MaxRelativeError(const std::vector<Complex>& computed, const std::vector<LongComplex>& ref,
                        long double scale) {
  EXPECT_EQ(computed.size(), ref.size());
  std::vector<bool> used(computed.size(), false);
  double worst = 0.0;
  for (const auto& z : ref) {
    std::size_t best = computed.size();
    long double best_d = std::numeric_limits<long double>::infinity();
    for (std::size_t i = 0; i < computed.size(); ++i) {
      if (used[i]) continue;
      const long double d = std::abs(LongComplex(computed[i]) * scale - z);
      if (d < best_d) {
        best_d = d;
        best = i;
      }
    }
    if (best == computed.size()) return std::numeric_limits<double>::infinity();
    used[best] = true;
    worst = std::max(worst, static_cast<double>(best_d / std::abs(z)));
  }
  return worst;
}

// ---- independent evaluation of the approximant --------------------------------------------

long double Factorial(int k) {
  long double f = 1;
  for (int i = 2; i <= k; ++i) f *= i;
  return f;
}

// Closed form c_k = (M+N-k)! N! / ((M+N)! k! (N-k)!) with factorials, not the recurrence.
long double ClosedForm(int m, int n, int k) {
  return Factorial(m + n - k) * Factorial(n) / (Factorial(m + n) * Factorial(k) * Factorial(n - k));
}

struct WideComplex {
  Wide re;
  Wide im;
};

WideComplex Mul(WideComplex a, WideComplex b) {
  return {a.re * b.re - a.im * b.im, a.re * b.im + a.im * b.re};
}

// P(z) = sum c_k z^k with c_k = ClosedForm formed in Wide by products of integers.
WideComplex EvaluateClosedForm(int m, int n, WideComplex z) {
  auto factorial = [](int k) {
    Wide f = 1;
    for (int i = 2; i <= k; ++i) f *= i;
    return f;
  };
  WideComplex value{0, 0};
  for (int k = n; k >= 0; --k) {
    const Wide c =
        factorial(m + n - k) * factorial(n) / (factorial(m + n) * factorial(k) * factorial(n - k));
    value = Mul(value, z);
    value.re += c;
  }
  return value;
}

// R(j y) = P_{M,N}(-j y) / P_{N,M}(j y), in x = omega T.
LongComplex ApproximantAt(int m, int n, long double y) {
  const WideComplex num = EvaluateClosedForm(n, m, {0, -static_cast<Wide>(y)});
  const WideComplex den = EvaluateClosedForm(m, n, {0, static_cast<Wide>(y)});
  const LongComplex a(static_cast<long double>(num.re), static_cast<long double>(num.im));
  const LongComplex b(static_cast<long double>(den.re), static_cast<long double>(den.im));
  return a / b;
}

// The error the band bounds: phase error |arg(R e^{jy})| and, for M != N, ||R| - 1|, in rad.
long double ApproximationError(int m, int n, long double y) {
  const LongComplex r = ApproximantAt(m, n, y);
  const long double phase = std::abs(std::arg(r * std::exp(LongComplex(0, y))));
  return m == n ? phase : std::max(phase, std::abs(std::abs(r) - 1));
}

// ---- coefficients --------------------------------------------------------------------------

void ExpectCoefficients(const Polynomial& p, const std::vector<double>& expected) {
  ASSERT_EQ(p.Degree() + 1, static_cast<int>(expected.size())) << p.ToString();
  for (std::size_t k = 0; k < expected.size(); ++k) {
    EXPECT_NEAR(p.Ascending()[k], expected[k], 2 * kEps * std::abs(expected[k])) << "k=" << k;
  }
}

TEST(PadeTest, SmallOrdersAreTheKnownRationals) {
  // [1/1] = (2 - x) / (2 + x)
  PadeApproximant p = Pade(1.0, 1);
  ExpectCoefficients(p.num, {1.0, -0.5});
  ExpectCoefficients(p.den, {1.0, 0.5});
  // [2/2] = (12 - 6x + x^2) / (12 + 6x + x^2)
  p = Pade(1.0, 2);
  ExpectCoefficients(p.num, {1.0, -0.5, 1.0 / 12});
  ExpectCoefficients(p.den, {1.0, 0.5, 1.0 / 12});
  // [3/3] = (120 - 60x + 12x^2 - x^3) / (120 + 60x + 12x^2 + x^3)
  p = Pade(1.0, 3);
  ExpectCoefficients(p.num, {1.0, -0.5, 0.1, -1.0 / 120});
  ExpectCoefficients(p.den, {1.0, 0.5, 0.1, 1.0 / 120});
  // [1/2] = (6 - 2x) / (6 + 4x + x^2);  [0/1] = 1 / (1 + x);  [2/1] = (6 - 4x + x^2) / (6 + 2x)
  p = Pade(1.0, 1, 2);
  ExpectCoefficients(p.num, {1.0, -1.0 / 3});
  ExpectCoefficients(p.den, {1.0, 2.0 / 3, 1.0 / 6});
  p = Pade(1.0, 0, 1);
  ExpectCoefficients(p.num, {1.0});
  ExpectCoefficients(p.den, {1.0, 1.0});
  p = Pade(1.0, 2, 1);
  ExpectCoefficients(p.num, {1.0, -2.0 / 3, 1.0 / 6});
  ExpectCoefficients(p.den, {1.0, 1.0 / 3});
}

TEST(PadeTest, CoefficientsAreInSWithTheDelayScaled) {
  // [2/2] of exp(-0.5 s): x = 0.5 s, so 12 D(s) = 12 + 3 s + 0.25 s^2.
  const PadeApproximant p = Pade(0.5, 2);
  const std::vector<double> den_descending = p.den.Descending();
  ASSERT_EQ(den_descending.size(), 3u);
  EXPECT_NEAR(12 * den_descending[0], 0.25, 4 * kEps);
  EXPECT_NEAR(12 * den_descending[1], 3.0, 4 * kEps);
  EXPECT_NEAR(12 * den_descending[2], 12.0, 4 * kEps);
  EXPECT_EQ(p.den[0], 1.0);
  EXPECT_EQ(p.num[0], 1.0);
  EXPECT_NEAR(12 * p.num[1], -3.0, 4 * kEps);
}

TEST(PadeTest, CoefficientsMatchTheClosedFormForEveryOrder) {
  for (int n = 1; n <= tol::kPadeMaxOrder; ++n) {
    for (int m : {0, n - 1, n, n + 1}) {
      if (m < 0 || m > tol::kPadeMaxOrder) continue;
      for (double t : {1.0, 0.37}) {
        const PadeApproximant p = Pade(t, m, n);
        ASSERT_EQ(p.den.Degree(), n);
        ASSERT_EQ(p.num.Degree(), m);
        for (int k = 0; k <= n; ++k) {
          const long double expected =
              ClosedForm(m, n, k) * std::pow(static_cast<long double>(t), k);
          EXPECT_NEAR(p.den[k], static_cast<double>(expected),
                      2 * kEps * static_cast<double>(std::abs(expected)))
              << "[" << m << "/" << n << "] T=" << t << " den k=" << k;
        }
        for (int k = 0; k <= m; ++k) {
          const long double expected =
              ClosedForm(n, m, k) * std::pow(-static_cast<long double>(t), k);
          EXPECT_NEAR(p.num[k], static_cast<double>(expected),
                      2 * kEps * static_cast<double>(std::abs(expected)))
              << "[" << m << "/" << n << "] T=" << t << " num k=" << k;
        }
      }
    }
  }
}

TEST(PadeTest, MatchesTheSeriesOfExpThroughOrderMPlusN) {
  // exp(-x) D(x) - N(x) = O(x^(M+N+1)): the defining property, with exp's series 1/k!.
  for (auto [m, n] : std::vector<std::pair<int, int>>{
           {0, 1}, {1, 1}, {2, 3}, {4, 4}, {6, 5}, {10, 10}, {12, 15}}) {
    const PadeApproximant p = Pade(1.0, m, n);
    for (int k = 0; k <= m + n + 1; ++k) {
      long double sum = 0;
      long double scale = 0;
      for (int i = 0; i <= std::min(k, n); ++i) {
        const long double term = p.den[i] * ((k - i) % 2 ? -1.0L : 1.0L) / Factorial(k - i);
        sum += term;
        scale += std::abs(term);
      }
      const long double expected = k <= m ? p.num[k] : 0.0L;
      if (k <= m + n) {
        EXPECT_LE(std::abs(sum - expected), 8 * kEps * scale) << m << "/" << n << " k=" << k;
      } else {
        // The first error term: M! N! / ((M+N)! (M+N+1)!) (Perron; Baker & Graves-Morris,
        // Pade Approximants, sec. 1.2), found here after heavy cancellation, so loosely.
        const long double error_term =
            Factorial(m) * Factorial(n) / (Factorial(m + n) * Factorial(m + n + 1));
        EXPECT_NEAR(static_cast<double>(std::abs(sum)), static_cast<double>(error_term),
                    static_cast<double>(64 * kEps * scale + 1e-6L * error_term))
            << m << "/" << n;
      }
    }
  }
}

// ---- poles and zeros -----------------------------------------------------------------------

TEST(PadeTest, PolesAndZerosMatchFiftyDigitValues) {
  int checked = 0;
  for (const auto& [key, ref] : ReferenceRoots()) {
    for (double t : {1.0, 0.25}) {
      const PadeApproximant p = Pade(t, key.m, key.n);
      const auto& computed = key.kind == "pole" ? p.poles : p.zeros;
      const double err = MaxRelativeError(computed, ref, t);
      EXPECT_LE(err, tol::kPadeRootAccuracy)
          << "[" << key.m << "/" << key.n << "] " << key.kind << " T=" << t;
      if (key.n <= 30 && key.m <= 31) {
        // Well inside the certified accuracy: the double values are within a few ulps.
        EXPECT_LE(err, 8 * kEps) << "[" << key.m << "/" << key.n << "] " << key.kind;
      }
      if (key.m == key.n && key.kind == "pole") {
        // [N/N] is all-pass: the zeros mirror the poles.
        std::vector<LongComplex> mirrored;
        for (const auto& z : ref) mirrored.emplace_back(-z.real(), z.imag());
        EXPECT_LE(MaxRelativeError(p.zeros, mirrored, t), tol::kPadeRootAccuracy);
      }
      ++checked;
    }
  }
  // Every [N/N] up to kPadeMaxOrder plus the [M/N] cases of the script.
  EXPECT_GE(checked, 2 * (tol::kPadeMaxOrder + 14));
}

TEST(PadeTest, RootsOfThePolynomialsAndOfASubstitutedLoopMatchFiftyDigitValues) {
  // The approximant's polynomials carry the factors of its certified roots: Roots() on them,
  // and on a loop with the delay substituted, gives the poles and zeros to a few ulps where the
  // expanded coefficients' roots lose digits (about 1e-5 relative at order 20 from a companion
  // matrix, see the README's Pade table).
  int checked = 0;
  for (int n : {4, 8, 12, 20, 30}) {
    const auto pole_ref = ReferenceRoots().find({n, n, "pole"});
    ASSERT_NE(pole_ref, ReferenceRoots().end()) << n;
    std::vector<LongComplex> zero_ref;
    for (const auto& z : pole_ref->second) zero_ref.emplace_back(-z.real(), z.imag());
    const double t = 0.25;
    const PadeApproximant p = Pade(t, n);
    EXPECT_LE(MaxRelativeError(p.den.Roots().All(), pole_ref->second, t), 8 * kEps) << n;
    EXPECT_LE(MaxRelativeError(p.num.Roots().All(), zero_ref, t), 8 * kEps) << n;
    // 1/(s + 40) with the delay: the approximant's poles and the plant's pole at -40.
    const TransferFunction g = SubstitutePade(
        TransferFunction(Polynomial::Constant(1.0), Polynomial::FromAscending({40.0, 1.0}), t), n);
    std::vector<Complex> poles = g.Den().Roots().All();
    const auto plant = std::find_if(poles.begin(), poles.end(),
                                    [](Complex z) { return std::abs(z + 40.0) < 1e-9; });
    ASSERT_NE(plant, poles.end()) << n;
    poles.erase(plant);
    EXPECT_LE(MaxRelativeError(poles, pole_ref->second, t), 8 * kEps) << n;
    EXPECT_LE(MaxRelativeError(g.Num().Roots().All(), zero_ref, t), 8 * kEps) << n;
    ++checked;
  }
  EXPECT_EQ(checked, 5);
}

TEST(PadeTest, EveryOrderUpToTheMaximumIsCertified) {
  // tol::kPadeMaxOrder is the order up to which every [M/N] meets tol::kPadeRootAccuracy; a
  // root that cannot be certified throws NumericalError.
  for (int n = 1; n <= tol::kPadeMaxOrder; ++n) {
    for (int m = 0; m <= tol::kPadeMaxOrder; ++m) {
      PadeApproximant p;
      ASSERT_NO_THROW(p = Pade(1.0, m, n)) << "[" << m << "/" << n << "]";
      ASSERT_EQ(p.poles.size(), static_cast<std::size_t>(n));
      ASSERT_EQ(p.zeros.size(), static_cast<std::size_t>(m));
      ASSERT_GT(p.band_rad_s, 0.0);
    }
  }
}

TEST(PadeTest, ConjugatePairsAreExactAndUpperFirst) {
  for (int n : {1, 2, 5, 17, 30, 40}) {
    for (int m : {n - 1, n}) {
      if (m < 0) continue;
      const PadeApproximant p = Pade(0.3, m, n);
      for (const auto* roots : {&p.poles, &p.zeros}) {
        for (std::size_t i = 0; i < roots->size(); ++i) {
          const Complex z = (*roots)[i];
          if (z.imag() == 0.0) continue;
          ASSERT_GT(z.imag(), 0.0) << "upper member first";
          ASSERT_LT(i + 1, roots->size());
          EXPECT_EQ((*roots)[i + 1], std::conj(z));
          ++i;
        }
      }
      int real_poles = 0;
      for (const auto& z : p.poles) real_poles += z.imag() == 0.0;
      EXPECT_EQ(real_poles, n % 2) << "[" << m << "/" << n << "]";
    }
  }
}

TEST(PadeTest, DiagonalApproximantsAreStableAndAllPass) {
  for (int n = 1; n <= tol::kPadeMaxOrder; ++n) {
    const PadeApproximant p = Pade(2.0, n);
    for (const auto& z : p.poles) EXPECT_LT(z.real(), 0.0);
    for (const auto& z : p.zeros) EXPECT_GT(z.real(), 0.0);
    for (double w : {0.1, 1.0, 10.0}) {
      const Complex s(0.0, w);
      EXPECT_NEAR(std::abs(p.num.Evaluate(s) / p.den.Evaluate(s)), 1.0, 1e-9) << n;
    }
  }
}

TEST(PadeTest, PolesScaleWithOneOverTheDelay) {
  const PadeApproximant unit = Pade(1.0, 12);
  for (double t : {1e-3, 0.07, 40.0}) {
    const PadeApproximant p = Pade(t, 12);
    ASSERT_EQ(p.poles.size(), unit.poles.size());
    for (std::size_t i = 0; i < p.poles.size(); ++i) {
      EXPECT_LE(std::abs(p.poles[i] * t - unit.poles[i]), 4 * kEps * std::abs(unit.poles[i]));
    }
  }
}

// ---- accurate band -------------------------------------------------------------------------

TEST(PadeTest, BandMatchesFiftyDigitValues) {
  for (const auto& r : ReadCsv("pade_band.csv")) {
    const int m = std::stoi(r[0]);
    const int n = std::stoi(r[1]);
    const double deg = std::stod(r[2]);
    const long double band_x = std::stold(r[3]);
    for (double t : {1.0, 2.5}) {
      const PadeApproximant p = Pade(t, m, n, PadeOptions{.phase_error_deg = deg});
      EXPECT_EQ(p.phase_error_deg, deg);
      EXPECT_NEAR(p.band_rad_s * t, static_cast<double>(band_x),
                  1e-12 * static_cast<double>(band_x))
          << "[" << m << "/" << n << "] at " << deg << " deg, T=" << t;
    }
  }
}

TEST(PadeTest, OneOneBandFollowsFromItsClosedForm) {
  // [1/1]: arg R(j w) = -2 atan(w T / 2), so the band edge solves 2 atan(y/2) - y = -bound.
  for (double deg : {0.1, 1.0, 5.0}) {
    const long double bound = deg * kPi / 180;
    long double lo = 1e-3L;
    long double hi = 3.0L;
    for (int i = 0; i < 200; ++i) {
      const long double mid = (lo + hi) / 2;
      (2 * std::atan(mid / 2) - mid + bound > 0 ? lo : hi) = mid;
    }
    for (double t : {1.0, 0.2}) {
      const PadeApproximant p = Pade(t, 1, PadeOptions{.phase_error_deg = deg});
      EXPECT_NEAR(p.band_rad_s * t, static_cast<double>(lo), 1e-12 * static_cast<double>(lo));
    }
  }
}

TEST(PadeTest, ErrorEqualsTheBoundAtTheBandEdgeAndStaysBelowInside) {
  const double t = 0.7;
  for (auto [m, n] : std::vector<std::pair<int, int>>{{1, 1},
                                                      {2, 2},
                                                      {5, 5},
                                                      {10, 10},
                                                      {20, 20},
                                                      {30, 30},
                                                      {40, 40},
                                                      {0, 1},
                                                      {1, 2},
                                                      {3, 5},
                                                      {6, 5},
                                                      {18, 20}}) {
    if (n > kWideMaxOrder) continue;
    for (double deg : {1.0, 0.2}) {
      const PadeApproximant p = Pade(t, m, n, PadeOptions{.phase_error_deg = deg});
      const long double bound = deg * kPi / 180;
      const long double y_edge = p.band_rad_s * t;
      const std::string what =
          "[" + std::to_string(m) + "/" + std::to_string(n) + "] " + std::to_string(deg) + " deg";
      EXPECT_NEAR(static_cast<double>(ApproximationError(m, n, y_edge) / bound), 1.0, 1e-9) << what;
      EXPECT_GT(ApproximationError(m, n, y_edge * (1 + 1e-8L)), bound) << what;
      for (int i = 1; i <= 300; ++i) {
        const long double y = y_edge * i / 300 * (1 - 1e-9L);
        ASSERT_LE(ApproximationError(m, n, y), bound) << what << " at omega T = " << y;
      }
      if (n <= 10) {
        // The same from the returned polynomials in s, in double.
        const Complex s(0.0, p.band_rad_s);
        const Complex r = p.num.Evaluate(s) / p.den.Evaluate(s);
        double err = std::abs(std::arg(r * std::exp(Complex(0.0, p.band_rad_s * t))));
        if (m != n) err = std::max(err, std::abs(std::abs(r) - 1.0));
        EXPECT_NEAR(err / static_cast<double>(bound), 1.0, 1e-9) << what;
      }
    }
  }
}

TEST(PadeTest, NonPositivePhaseErrorMeansTheDefault) {
  const PadeApproximant def = Pade(0.1, 6);
  EXPECT_EQ(def.phase_error_deg, tol::kPadePhaseErrorDeg);
  for (double deg : {0.0, -3.0}) {
    const PadeApproximant p = Pade(0.1, 6, PadeOptions{.phase_error_deg = deg});
    EXPECT_EQ(p.phase_error_deg, tol::kPadePhaseErrorDeg);
    EXPECT_EQ(p.band_rad_s, def.band_rad_s);
  }
  // A looser bound gives a wider band.
  EXPECT_GT(Pade(0.1, 6, PadeOptions{.phase_error_deg = 10.0}).band_rad_s, def.band_rad_s);
}

// ---- zero delay, errors, substitution ------------------------------------------------------

TEST(PadeTest, ZeroDelayIsExactlyOne) {
  const PadeApproximant p = Pade(0.0, 3, 7);
  EXPECT_EQ(p.num, Polynomial::Constant(1.0));
  EXPECT_EQ(p.den, Polynomial::Constant(1.0));
  EXPECT_TRUE(p.poles.empty());
  EXPECT_TRUE(p.zeros.empty());
  EXPECT_EQ(p.band_rad_s, std::numeric_limits<double>::infinity());
  EXPECT_EQ(p.num_order, 3);
  EXPECT_EQ(p.den_order, 7);
  EXPECT_EQ(p.delay_s, 0.0);
}

template <typename F>
std::string InputName(F&& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.where().input;
  }
  return "<no InputError>";
}

TEST(PadeTest, BadInputIsRefusedNamingIt) {
  const double inf = std::numeric_limits<double>::infinity();
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(InputName([] { Pade(-0.1, 3); }), "delay_s");
  EXPECT_EQ(InputName([&] { Pade(inf, 3); }), "delay_s");
  EXPECT_EQ(InputName([&] { Pade(nan, 3); }), "delay_s");
  EXPECT_EQ(InputName([] { Pade(0.1, 0); }), "order");
  EXPECT_EQ(InputName([] { Pade(0.1, -2); }), "order");
  EXPECT_EQ(InputName([] { Pade(0.1, tol::kPadeMaxOrder + 1); }), "order");
  EXPECT_EQ(InputName([] { Pade(0.0, 0); }), "order");  // checked even when T = 0
  EXPECT_EQ(InputName([] { Pade(0.1, -1, 3); }), "num_order");
  EXPECT_EQ(InputName([] { Pade(0.1, tol::kPadeMaxOrder + 1, 3); }), "num_order");
  EXPECT_EQ(InputName([] { Pade(0.1, 2, 0); }), "den_order");
  EXPECT_EQ(InputName([&] { Pade(0.1, 3, PadeOptions{.phase_error_deg = nan}); }), "PadeOptions");
  EXPECT_EQ(InputName([&] { Pade(0.1, 3, PadeOptions{.phase_error_deg = inf}); }), "PadeOptions");
  EXPECT_EQ(InputName([] { Pade(0.1, 3, PadeOptions{.phase_error_deg = 91}); }), "PadeOptions");
  // Coefficients c_k T^k outside the double range: 1e-7^40 / 80!*40! underflows, 1e200^3 overflows.
  EXPECT_EQ(InputName([] { Pade(1e-7, 40); }), "delay_s");
  EXPECT_EQ(InputName([] { Pade(1e200, 3); }), "delay_s");
  EXPECT_NO_THROW(Pade(1e-3, 40));
  EXPECT_NO_THROW(Pade(1e3, 40));

  std::string why;
  EXPECT_TRUE(PadeOptions{}.IsValid(&why));
  EXPECT_FALSE(PadeOptions{.phase_error_deg = nan}.IsValid(&why));
  EXPECT_FALSE(why.empty());
}

TEST(PadeTest, SubstitutionReplacesTheDelay) {
  const TransferFunction g(Polynomial::FromAscending({1.0, 1.0}),
                           Polynomial::FromAscending({3.0, 2.0, 1.0}), 0.2);
  const int order = 4;
  const TransferFunction h = SubstitutePade(g, order);
  EXPECT_FALSE(h.HasDelay());
  EXPECT_EQ(h.Num().Degree(), 1 + order);
  EXPECT_EQ(h.Den().Degree(), 2 + order);
  const PadeApproximant p = Pade(0.2, order);
  for (double w : {0.01, 0.5, 3.0, 0.9 * p.band_rad_s}) {
    const Complex s(0.0, w);
    const Complex rational = (1.0 + s) / (3.0 + 2.0 * s + s * s);
    // Inside the band the substitute follows the exact delay within the phase bound.
    const Complex exact = rational * std::exp(-0.2 * s);
    EXPECT_LE(std::abs(h.Evaluate(s) - exact),
              std::abs(exact) * tol::kPadePhaseErrorDeg * std::numbers::pi / 180)
        << w;
    // And it is exactly the rational part times the approximant.
    const Complex r = p.num.Evaluate(s) / p.den.Evaluate(s);
    EXPECT_LE(std::abs(h.Evaluate(s) - rational * r), 1e-13 * std::abs(rational));
  }
  const TransferFunction free(Polynomial::FromAscending({2.0}),
                              Polynomial::FromAscending({1.0, 1.0}));
  const TransferFunction same = SubstitutePade(free, order);
  EXPECT_EQ(same.Num(), free.Num());
  EXPECT_EQ(same.Den(), free.Den());
  EXPECT_EQ(InputName([&] { SubstitutePade(g, 0); }), "order");
}

TEST(PadeTest, AsTransferFunctionIsDelayFree) {
  const PadeApproximant p = Pade(0.3, 2, 3);
  const TransferFunction g = p.AsTransferFunction();
  EXPECT_FALSE(g.HasDelay());
  EXPECT_EQ(g.Num(), p.num);
  EXPECT_EQ(g.Den(), p.den);
}

}  // namespace
}  // namespace locus
