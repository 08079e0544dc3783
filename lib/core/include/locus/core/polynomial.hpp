// Polynomials with real coefficients, stored in ascending powers of s.
//
//   p(s) = a[0] + a[1] s + ... + a[n] s^n
//
// Construction says the order: FromAscending({a0, a1, ...}) or FromDescending({an, ..., a0})
// (MATLAB's order). The zero polynomial has no coefficients and Degree() == -1. Leading zero
// coefficients are never stored (exact zeros are dropped on construction; negligible ones are
// dropped only by Trimmed(), which reports what it removed).
#pragma once

#include <complex>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "locus/core/tolerances.hpp"

namespace locus {

using Complex = std::complex<double>;

/// p(s) = mantissa * s^power: a value that does not overflow for |s| > 1 and high degree.
/// For |s| <= 1, power is 0 and mantissa is p(s). Value() multiplies out (may overflow).
struct ScaledValue {
  Complex mantissa;
  int power = 0;
  Complex Value(Complex s) const;
};

/// A distinct root with its multiplicity and the accuracy it was accepted with.
struct Root {
  Complex value;
  int multiplicity = 1;
  double backward_error =
      0.0;                 ///< |p(r)| / sum|a_k||r|^k at the accepted value (of p^(m-1) for m>1)
  bool clustered = false;  ///< found inside a cluster of close eigenvalues
  /// Estimated relative forward error: eps * kappa, kappa = sum|a_k||r|^k / (|r| |p'(r)|)
  /// for a simple root (|r| replaced by 1 at r = 0). For an m-fold root it is eps kappa_m,
  /// kappa_m = sum|a_k||r|^k / (|r|^m |p^(m)(r)|/m!): the accuracy of the cluster's centre (the
  /// mean of the m nearby roots, as well conditioned as a simple root); each copy alone can
  /// move by about (eps kappa_m)^(1/m) under a perturbation of the coefficients.
  double forward_error_estimate = 0.0;
};

struct RootsOptions {
  double leading_trim = tol::kLeadingTrim;  ///< see tol::kLeadingTrim; 0 disables trimming
  double backward_error = tol::kRootBackwardError;
  double cluster = tol::kRootCluster;
  double multiple_root_factor = tol::kMultipleRootFactor;
  int polish_iterations = tol::kRootPolishIterations;
  /// Approximations to start the Aberth iteration from, one per root (Degree() of them), for
  /// instance a closed-loop polynomial's open-loop poles. They shorten the iteration, nothing
  /// else: the values found are polished and tested as always, and when there are not Degree()
  /// finite ones, or the iteration from them does not settle, the usual starting points are used.
  std::vector<Complex> starting_points;
  bool IsValid(std::string* why) const;
};

/// What Polynomial::Roots found. `roots` lists distinct roots (conjugate pairs both present,
/// upper one first), with multiplicity; All() repeats each by its multiplicity.
struct RootsResult {
  std::vector<Root> roots;
  int zero_roots = 0;  ///< exact roots at s = 0 (trailing zero coefficients), included in roots
  int trimmed_leading = 0;  ///< leading coefficients dropped as negligible (see leading_trim)
  int degree = 0;           ///< degree actually solved: Degree() - trimmed_leading
  bool converged = true;    ///< every root met the backward-error test
  /// Every root's forward_error_estimate is at most tol::kRootForwardErrorWarn. A root can meet
  /// the backward-error test (it is an exact root of a polynomial within eps of p) and still be
  /// far from the root of p itself when p is ill-conditioned (roots crowded in one sector,
  /// Wilkinson-like polynomials); then this is false and `message` names the worst root.
  bool accurate = true;
  double worst_forward_error_estimate = 0.0;
  std::string message;               ///< why not, or what was trimmed; empty when all is plain
  std::vector<Complex> All() const;  ///< every root repeated by multiplicity
};

class Polynomial {
 public:
  Polynomial() = default;  ///< the zero polynomial
  /// a[k] is the coefficient of s^k. Throws InputError on NaN or Inf.
  static Polynomial FromAscending(std::vector<double> ascending);
  /// c[0] is the coefficient of s^n (MATLAB's order). Throws InputError on NaN or Inf.
  static Polynomial FromDescending(std::span<const double> descending);
  /// leading * prod (s - r). Complex roots must come in conjugate pairs (within 1e-12
  /// relative), else InputError. The product is formed with real quadratic factors.
  static Polynomial FromRoots(std::span<const Complex> roots, double leading = 1.0);
  static Polynomial Constant(double c);
  /// These coefficients with the factorisation of `factored` (a product of the same degree,
  /// e.g. FromRoots of roots known more accurately than these coefficients give them), which
  /// Roots() then roots factor by factor; factored's own coefficients are not used. InputError
  /// when the degrees differ; without factors in `factored`, none are kept.
  Polynomial WithFactorsOf(const Polynomial& factored) const;
  /// The polynomial s.
  static Polynomial S();

  int Degree() const { return static_cast<int>(a_.size()) - 1; }
  bool IsZero() const { return a_.empty(); }
  const std::vector<double>& Ascending() const { return a_; }
  std::vector<double> Descending() const;
  /// Coefficient of s^k (0 beyond the degree).
  double operator[](int k) const;
  double Leading() const { return a_.empty() ? 0.0 : a_.back(); }
  /// Number of exact zero coefficients at the low end (the multiplicity of the root s = 0).
  int LowestPower() const;

  // Arithmetic. + and - set cancellation noise to exactly zero (tol::kCancellation).
  friend Polynomial operator+(const Polynomial& p, const Polynomial& q);
  friend Polynomial operator-(const Polynomial& p, const Polynomial& q);
  friend Polynomial operator*(const Polynomial& p, const Polynomial& q);
  friend Polynomial operator*(double c, const Polynomial& p);
  friend Polynomial operator-(const Polynomial& p);
  Polynomial& operator+=(const Polynomial& q) { return *this = *this + q; }
  Polynomial& operator-=(const Polynomial& q) { return *this = *this - q; }
  Polynomial& operator*=(const Polynomial& q) { return *this = *this * q; }
  friend bool operator==(const Polynomial& p, const Polynomial& q) { return p.a_ == q.a_; }
  /// p^k for k >= 0.
  Polynomial Pow(int k) const;
  /// Quotient and remainder of p / d; throws InputError when d is zero.
  struct DivMod;
  DivMod Divide(const Polynomial& d) const;

  Polynomial Derivative(int order = 1) const;
  /// p(a s): coefficient k multiplied by a^k.
  Polynomial Scaled(double a) const;
  /// s^n p(1/s): the coefficients reversed (degree kept).
  Polynomial Reversed() const;

  // Evaluation. Horner in the given variable; EvaluateScaled runs Horner in 1/s for |s| > 1 so
  // that wide coefficient ranges and high degrees neither overflow nor lose the small terms.
  double Evaluate(double s) const;
  Complex Evaluate(Complex s) const;
  ScaledValue EvaluateScaled(Complex s) const;
  /// sum |a_k| |s|^k: the scale of the rounding error of Evaluate(s) (gamma_2n times this).
  double AbsSum(double abs_s) const;

  /// Leading coefficients whose term is negligible (see tol::kLeadingTrim).
  struct TrimResult;
  TrimResult Trimmed(double leading_trim = tol::kLeadingTrim) const;

  /// Roots: balanced companion-matrix eigenvalues (Eigen) of the scaled polynomial, Newton
  /// polishing on p, a backward-error acceptance test, and cluster analysis that reports
  /// multiple roots with their multiplicity (the centre refined as a simple root of p^(m-1)).
  /// Exact zero roots are taken out first. Throws InputError on the zero polynomial.
  /// Accuracy: simple roots to about cond * eps; an m-fold root to about eps after refinement.
  ///
  /// A polynomial formed as a product (operator*, Pow, FromRoots; kept by scaling and
  /// negation) remembers its factors, and Roots() roots each factor instead of the expanded
  /// coefficients: the roots of the product the user wrote, each as accurate as its factor
  /// (the expanded coefficients of a high-degree product are rounded and can be far more
  /// ill-conditioned), and cheaper (degree-2 factors in closed form). Equal roots of different
  /// factors merge into one root whose multiplicity is the sum (they are equal when they differ
  /// by no more than tol::kFactorRootMerge relative). A root's backward and forward error
  /// then refer to the factor it came from. When a factor needs leading-coefficient trimming,
  /// or the factors' degrees or zero roots do not add up to the product's (underflow in the
  /// expansion), Roots() roots the expanded coefficients instead.
  RootsResult Roots(const RootsOptions& options = {}) const;
  /// The number of factors Roots() uses: 0 when the polynomial carries no factorisation (it is
  /// rooted as one), else at least 2 (factors of degree >= 1; constants are not kept).
  int FactorCount() const { return factors_ ? static_cast<int>(factors_->size()) : 0; }

  /// "s^3 + 2 s^2 - 0.5" (descending, %.10g).
  std::string ToString(const std::string& var = "s") const;

 private:
  explicit Polynomial(std::vector<double> a);
  void Normalize();  // drop exact leading zeros
  /// Appends x's factors (x itself when it has none and degree >= 1) to out.
  static void AppendFactors(const Polynomial& x, std::vector<Polynomial>* out);
  RootsResult RootsFromFactors(const RootsOptions& options, bool* ok) const;
  std::vector<double> a_;
  /// Factors of degree >= 1 (none of them factored further) whose product is this polynomial up
  /// to a nonzero constant and the rounding of the expansion; null when none are known.
  std::shared_ptr<const std::vector<Polynomial>> factors_;
};

struct Polynomial::DivMod {
  Polynomial quotient;
  Polynomial remainder;
};

struct Polynomial::TrimResult {
  Polynomial polynomial;
  std::vector<double> removed;  ///< the dropped leading coefficients, highest power first
};

}  // namespace locus
