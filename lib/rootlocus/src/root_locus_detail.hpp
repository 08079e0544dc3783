// Private parts of the root-locus unit: factored evaluation of D and N, the loop data every
// part shares, the assignment solver, the special points and the continuation tracer.
#pragma once

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "locus/core/polynomial.hpp"
#include "locus/core/transfer_function.hpp"
#include "locus/rootlocus/root_locus.hpp"
#include "locus/rootlocus/tolerances.hpp"

namespace locus::detail {

/// |z| without hypot's care for overflow where it cannot occur (|z| in [1e-145, 1e145]).
inline double Modulus(Complex z) {
  const double n = z.real() * z.real() + z.imag() * z.imag();
  if (n > 1e-290 && n < 1e290) return std::sqrt(n);
  if (z.real() == 0.0 && z.imag() == 0.0) return 0.0;  // a converged step: no hypot call
  return std::abs(z);
}

/// Modulus(d) <= r, without the square root where a component alone exceeds r (Modulus rounds to
/// at least max(|Re d|, |Im d|): sqrt(fl(x^2) + y^2) >= |x|). False for a NaN, as Modulus's test.
inline bool ModulusAtMost(Complex d, double r) {
  if (std::max(std::abs(d.real()), std::abs(d.imag())) > r) return false;
  return Modulus(d) <= r;
}

/// |z|^2 (no hypot).
inline double Norm2(Complex z) {
  return z.real() * z.real() + z.imag() * z.imag();
}

/// 1 / z with one real division (no libgcc complex division) where |z|^2 is in [1e-290, 1e290];
/// the complex division beyond.
inline Complex Reciprocal(Complex z) {
  const double n = z.real() * z.real() + z.imag() * z.imag();
  if (n > 1e-290 && n < 1e290) {
    const double r = 1.0 / n;
    return {z.real() * r, -z.imag() * r};
  }
  return 1.0 / z;
}

/// A complex number mantissa * 2^exponent: products of many factors without overflow.
struct ScaledComplex {
  Complex mantissa = 1.0;
  int exponent = 0;
  /// mantissa *= z in real arithmetic, renormalised when |mantissa| leaves [2^-200, 2^200]
  /// (inline: the common path is two comparisons).
  void Multiply(Complex z) {
    const double r = mantissa.real() * z.real() - mantissa.imag() * z.imag();
    const double i = mantissa.real() * z.imag() + mantissa.imag() * z.real();
    mantissa = Complex(r, i);
    const double mag = std::max(std::abs(r), std::abs(i));
    if (mag > 0x1p200 || mag < 0x1p-200) [[unlikely]]
      Rescale();
  }
  /// Moves the binary exponent of the mantissa into exponent (zero and non-finite unchanged).
  void Rescale();
  void Divide(Complex z);
  /// The value as a double complex (0 or inf when out of range).
  Complex Value() const;
  /// this / other as a double complex.
  Complex Ratio(const ScaledComplex& other) const;
  double Log2Abs() const;
};

/// A distinct root with multiplicity.
struct Factor {
  Complex root;
  int multiplicity = 1;
};

/// lead * prod (s - root)^multiplicity.
struct Factored {
  double lead = 0.0;
  std::vector<Factor> factors;
  int degree = 0;
  ScaledComplex Value(Complex s) const;
  /// The value with the factor of `skip` (an index into factors) left out.
  ScaledComplex ValueWithout(Complex s, std::size_t skip) const;
  /// sum m / (s - r) and sum m / (s - r)^2: p'/p and (p'/p)^2 - p''/p.
  void LogDerivatives(Complex s, Complex* first, Complex* second) const;
  std::vector<Complex> All() const;
  /// Value and LogDerivatives in one pass, a conjugate pair (r, conj r) of equal multiplicity as
  /// one factor: (s - r)(s - conj r) = (a^2 - b c) + j a (b + c) with a = Re(s - r),
  /// b = Im s - Im r, c = Im s + Im r (as accurate as the product of the two differences), and
  /// 1/(s - r) + 1/(s - conj r) = (2 a + j (b + c)) / that, the squares' sum from the same.
  /// Uses the pairing of Pair() (all factors single until it is called).
  void Evaluate(Complex s, ScaledComplex* value, Complex* first, Complex* second) const;
  /// Groups the factors into conjugate pairs and single (real or unpaired) roots.
  void Pair();
  std::vector<Factor> singles;  ///< set by Pair()
  std::vector<Factor> pairs;    ///< the upper root of each pair, set by Pair()
  bool paired = false;
  bool simple = false;  ///< set by Pair(): every factor of multiplicity 1
  /// Set by Pair(): every single is real (a pair's product and sums are then real at a real s).
  bool real_singles = false;
  /// Set by Pair() when simple: the roots of singles and of pairs two at a time (the real parts
  /// of roots k and k + 1, then their imaginary parts; an odd group's last lane a copy of its
  /// other) for the evaluation of two factors at once (root_locus_eval.cpp).
  struct alignas(16) RootLanes {
    double re[2];
    double im[2];
  };
  std::vector<RootLanes> single_lanes;  ///< set by Pair() when simple
  std::vector<RootLanes> pair_lanes;    ///< set by Pair() when simple
};

/// Everything about the (reduced) loop G = N/D exp(-sT) the parts of the unit share.
struct LoopData {
  Polynomial num;  ///< reduced: cancelled pairs removed
  Polynomial den;
  double delay_s = 0.0;
  Factored fnum;
  Factored fden;
  int n = 0;                 ///< deg D
  int m = 0;                 ///< deg N
  double sign = 1.0;         ///< +1: K >= 0; -1: K <= 0 (0-degree locus)
  double scale = 1.0;        ///< R: largest modulus of a pole, zero or the centroid (1 if none)
  double scale_floor = 1.0;  ///< smallest non-zero modulus of a pole or zero (R if none)
  std::vector<std::string> notes;
  /// max(|s|, scale_floor) (inline: called on every corrector step and acceptance test).
  double LocalScale(Complex s) const { return std::max(Modulus(s), scale_floor); }
  /// K = -D(s) e^(sT) / N(s) (infinite at a zero, 0 at a pole).
  Complex GainAt(Complex s) const;
};

/// Is s a multiple root of D + K N e^(-sT) with K = -D e^(sT) / N (see tol::kLocusMultipleRoot)?
bool IsMultipleRoot(const LoopData& loop, Complex s);

/// Builds LoopData from G: the roots of D and N once, pole/zero pairs closer than
/// cancel_tolerance removed (TransferFunction::Minimal's rule; their midpoints in *cancelled),
/// the reduced polynomials rebuilt from the remaining roots when anything cancelled.
LoopData PrepareLoop(const TransferFunction& g, bool negative, double cancel_tolerance,
                     std::vector<Complex>* cancelled = nullptr);

/// A root of N D' - N' D (N (D' + T D) - N' D with a delay), the members of a multiple root that
/// the eigenvalues left apart merged back, with K = -D e^(sT) / N there.
struct BreakawayCandidate {
  Complex s;
  int multiplicity = 1;  ///< as a root of N D' - N' D
  Complex gain;
  bool multiple_root = false;  ///< IsMultipleRoot(s): s is a multiple root of D + K N
  bool at_pole_or_zero = false;
};
std::vector<BreakawayCandidate> FindBreakawayCandidates(const LoopData& loop);

/// D + K N and its derivatives at s, all divided by one common positive scale S. kn = K N / S.
struct CharValue {
  Complex d;    ///< D / S
  Complex kn;   ///< K N / S
  Complex f;    ///< (D + K N) / S
  Complex f1;   ///< (D' + K N') / S
  Complex f2;   ///< (D'' + K N'') / S
  Complex kn1;  ///< K N' / S
  bool finite = true;
  int exponent = 0;          ///< S = 2^exponent
  double Residual() const {  ///< |f| / (|d| + |kn|)
    const double denom = Modulus(d) + Modulus(kn);
    return denom > 0.0 ? Modulus(f) / denom : 0.0;
  }
};
CharValue EvaluateCharacteristic(const LoopData& loop, Complex s, double gain);
/// The same into *out (every field set: no copy of the result in a corrector loop).
void EvaluateCharacteristic(const LoopData& loop, Complex s, double gain, CharValue* out);
/// `near` with d, kn and f replaced by their values at s (same scale S; D and N only, no
/// derivative sums): the residual at s with the derivatives of a nearby evaluation.
CharValue EvaluateCharacteristicValue(const LoopData& loop, Complex s, double gain,
                                      const CharValue& near);
/// The same in place: *cv's d, kn and f replaced by their values at s (its scale and
/// derivatives kept).
void EvaluateCharacteristicValue(const LoopData& loop, Complex s, double gain, CharValue* cv);

/// Minimum-cost perfect assignment of rows to columns of a square cost matrix (Hungarian method,
/// O(n^3)). Returns column[row].
std::vector<int> Assign(const std::vector<std::vector<double>>& cost);

// --- certified roots (root_locus_roots.cpp) -----------------------------------------------------
/// Whether the discs |z - centre_i| <= radius_i are pairwise disjoint (with a rounding margin).
bool DiscsDisjoint(const std::vector<Complex>& centre, const std::vector<double>& radius);
/// Radii n |W_i| (upper bounds, rounding included) of the inclusion discs of the roots of p
/// around the n points z (see root_locus_roots.cpp), when those discs are pairwise disjoint: each
/// then holds exactly one root of p. Empty when deg p != z.size(), points coincide or discs meet.
std::optional<std::vector<double>> InclusionRadii(const Polynomial& p,
                                                  const std::vector<Complex>& z);
/// All roots of p by Aberth-Ehrlich iteration, each certified by a disjoint inclusion disc
/// (forward_error_estimate: its radius over |root|), real roots exactly real and complex ones in
/// exact conjugate pairs (decided by the discs). Empty when any step of that fails (clusters,
/// multiple roots, no convergence in 60 sweeps).
std::optional<RootsResult> CertifiedRoots(const Polynomial& p);
/// The roots of B = N D' - N' D (delay-free, deg N < deg D) by Aberth-Ehrlich iteration on the
/// factored form B = N D (D'/D - N'/N), each certified by a disjoint inclusion disc of B (as
/// the product of the factors); empty when that fails or below degree 12 (where Polynomial::Roots
/// on the expanded B is cheap). `b` is the expanded B (start points).
std::optional<std::vector<Complex>> CertifiedBreakawayRoots(const LoopData& loop,
                                                            const Polynomial& b);
/// The same iteration from the given starts (deg B of them), at any degree; empty when it fails.
std::optional<std::vector<Complex>> CertifiedBreakawayRootsFrom(const LoopData& loop,
                                                                std::vector<Complex> starts);
/// Starting values for CertifiedBreakawayRoots (deg = deg B of them, or empty): `local`, each
/// pole's or zero's own balance point where that is near it; else a tenth of the way toward the
/// nearest other pole or zero (the rule before session 19). See root_locus_roots.cpp.
std::vector<Complex> BreakawayStarts(const LoopData& loop, int deg, bool local);
/// CertifiedRoots from degree 12 on for a polynomial without a known factorisation, else (and
/// when it fails: multiple roots, clusters) Polynomial::Roots without leading trim.
RootsResult LocusRoots(const Polynomial& p);

// --- special points (root_locus_special.cpp) ---------------------------------------------------
struct GainRange {
  double min = 0.0;  ///< magnitudes
  double max = 0.0;  ///< <= 0: no upper limit
  bool Contains(double abs_gain) const;
};
std::vector<BreakawayPoint> FindBreakaways(const LoopData& loop,
                                           const std::vector<BreakawayCandidate>& candidates,
                                           const GainRange& range, double real_gain_tolerance);
LocusAsymptotes FindAsymptotes(const LoopData& loop);
std::vector<DepartureAngle> FindDepartures(const LoopData& loop);
std::vector<ArrivalAngle> FindArrivals(const LoopData& loop);
/// Delay-free loop: the positive real roots of the polynomial along the ray s = r e^(j psi).
std::vector<DampingPoint> RationalRayCrossings(const LoopData& loop, double psi,
                                               const GainRange& range, bool jw_axis);
/// Loop with delay: the phase condition along the ray, at most `cap` crossings, lowest r first.
/// *more is set when more crossings exist beyond the ones returned.
std::vector<DampingPoint> DelayRayCrossings(const LoopData& loop, double psi,
                                            const GainRange& range, int cap, bool* more);
/// The s = 0 crossing (K = -D(0)/N(0) of the locus sign, finite, non-zero, in range).
std::optional<double> OriginCrossingGain(const LoopData& loop, const GainRange& range);

// --- tracer (root_locus_tracer.cpp) ------------------------------------------------------------
struct TraceSettings {
  double chord = 0.0;
  double turn_rad = 0.0;
  double residual = 0.0;
  double end = 0.0;
  double pc = tol::kLocusPredictorCorrector;
  int max_points = 0;
  long max_work = 0;
  double gain_min = 0.0;  ///< magnitudes
  double gain_max = 0.0;  ///< > 0 fixed; <= 0 automatic (estimate in auto_gain_max)
  double auto_gain_max = 0.0;
  bool keep_all_points = false;  ///< RootLocusOptions::keep_all_points
  /// The local expansions at K = 0 and K = infinity converge up to the nearest finite branch
  /// point of s(K): the smallest and largest |K| of the candidates (complex gains included) and
  /// of K* (deg N = deg D).
  double branch_point_min = std::numeric_limits<double>::infinity();
  double branch_point_max = 0.0;
};
struct TraceOutput {
  std::vector<std::vector<LocusPoint>> branches;
  std::vector<std::vector<LocusPoint>> gain_marks;  ///< per branch, at |K| = 10^n
  std::vector<BranchEnd> ends;
  double gain_max = 0.0;
};
/// Traces every branch of the reduced delay-free loop; fills the counters of *diag.
TraceOutput TraceBranches(const LoopData& loop, const std::vector<BreakawayPoint>& breakaways,
                          const LocusAsymptotes& asymptotes, const TraceSettings& settings,
                          RootLocusDiagnostics* diag);

/// Degrees normalised to (-180, 180].
double NormalizeDeg(double deg);

}  // namespace locus::detail
