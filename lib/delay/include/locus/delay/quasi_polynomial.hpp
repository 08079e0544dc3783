// The characteristic quasi-polynomial of a loop with an input delay, and Newton's method on it.
//
// For G(s) = N(s)/D(s) e^(-sT) the closed-loop poles of 1 + K G = 0 are the roots of
//   F(s, K) = D(s) + K N(s) e^(-sT),
// whose derivatives are
//   dF/ds = D'(s) + K e^(-sT) (N'(s) - T N(s)),   dF/dK = N(s) e^(-sT).
// For T > 0, F has infinitely many roots; Newton finds the one in whose basin it starts (a
// Pade estimate, typically), and the caller checks that it is the root it meant.
//
// Two Newton iterations share the evaluation, the options and the acceptance:
//   QuasiPolynomialRoot: in complex s at a fixed K, s <- s - F/F_s; it stops when
//     |step| <= step_rel max(|s|, 1), s the iterate after the step (NewtonStepConverged);
//   QuasiPolynomialRootAtFrequency: in the real pair (sigma, K), s = sigma + j omega with omega
//     fixed (the gain at which a root oscillates at omega): F = 0 as two real equations,
//       [Re F_s  Re F_K] [d sigma]     [Re F]
//       [Im F_s  Im F_K] [dK     ] = - [Im F]     (dF/dsigma = F_s, F being analytic in s),
//     solved by Cramer's rule; it stops when |d sigma| <= step_rel |s| (s before the step) and
//     |dK| <= step_rel |K| (K after the step), the two unknowns having unrelated scales.
// Either accepts its last iterate (converged = true) only when the stop rule was met within
// max_iterations and the relative residual
//   |F| / (|D(s)| + |K N(s) e^(-sT)|)       (RelativeResidual; 0 when both terms vanish)
// is at most options.residual. Otherwise converged = false: the result still holds the last
// iterate and its residual (inf or NaN when F overflowed), for the caller's message; it is not a
// root. A non-finite start, a zero derivative F_s = 0 or a singular 2x2 system stops the
// iteration unconverged. Nothing is thrown for a failed iteration; InputError only for invalid
// options or a delay that is negative or not finite.
//
// Limits: D, N and their derivatives are evaluated by Horner in double precision and e^(-sT) by
// std::exp, so the residual of a simple root is a few eps times its condition number; Newton
// converges quadratically near a simple root, linearly near a multiple root (where max_iterations
// may run out). e^(-sT) overflows for Re(s) T < -709 (then F is not finite and the iteration
// stops unconverged).
#pragma once

#include <string>

#include "locus/core/polynomial.hpp"
#include "locus/core/transfer_function.hpp"
#include "locus/delay/tolerances.hpp"

namespace locus {

/// F = D + K N e^(-sT) and its derivatives at one (s, K).
struct QuasiPolynomialValue {
  Complex f;    ///< D(s) + K N(s) e^(-sT)
  Complex f_s;  ///< dF/ds = D'(s) + K e^(-sT) (N'(s) - T N(s))
  Complex f_k;  ///< dF/dK = N(s) e^(-sT)
};

/// The characteristic quasi-polynomial D(s) + K N(s) e^(-sT) of 1 + K N/D e^(-sT), with D' and
/// N' formed once.
class QuasiPolynomial {
 public:
  /// From D, N and the delay T in seconds; InputError unless T is finite and >= 0.
  QuasiPolynomial(Polynomial den, Polynomial num, double delay_s);
  /// From G = N/D e^(-sT) (TransferFunction's Num, Den and Delay): the roots in s are the
  /// closed-loop poles of 1 + K G at gain K.
  explicit QuasiPolynomial(const TransferFunction& g);

  /// F, dF/ds and dF/dK at s and gain K (see QuasiPolynomialValue).
  QuasiPolynomialValue Evaluate(Complex s, double gain) const;
  /// RelativeResidual(D(s), K N(s) e^(-sT)): |F| / (|D| + |K N e^(-sT)|).
  double Residual(Complex s, double gain) const;

  const Polynomial& Den() const { return den_; }
  const Polynomial& Num() const { return num_; }
  double Delay() const { return delay_s_; }

 private:
  Polynomial den_, num_, dden_, dnum_;
  double delay_s_ = 0.0;
};

/// The options of the Newton iterations (a value <= 0 means the default below).
struct QuasiPolynomialNewtonOptions {
  /// Stop rule: steps below this relative to the iterate (see the file comment).
  double step_rel = tol::kQuasiPolynomialNewtonStepRel;
  /// Acceptance: relative residual at most this.
  double residual = tol::kQuasiPolynomialResidual;
  /// At most this many Newton steps.
  int max_iterations = tol::kQuasiPolynomialNewtonMaxIterations;
  /// False (with the reason) when step_rel or residual is not finite or step_rel >= 1.
  bool IsValid(std::string* why) const;
};

/// What a Newton iteration on F found.
struct QuasiPolynomialRootResult {
  Complex s;                    ///< the last iterate (a root only when converged)
  double gain = 0.0;            ///< K: the given gain, or the last iterate in (sigma, K)
  int iterations = 0;           ///< Newton steps taken
  double residual = 0.0;        ///< |F| / (|D| + |K N e^(-sT)|) at (s, gain)
  bool step_converged = false;  ///< the stop rule was met within max_iterations
  bool converged = false;       ///< step_converged and residual <= the options' residual
};

/// Newton in s on F(s, K) = 0 at the fixed gain K from `start` (see the file comment).
/// InputError for invalid options.
QuasiPolynomialRootResult QuasiPolynomialRoot(const QuasiPolynomial& q, double gain, Complex start,
                                              const QuasiPolynomialNewtonOptions& options = {});

/// Newton in (sigma, K) on F(sigma + j omega, K) = 0 at the fixed omega from (sigma_start,
/// gain_start) (see the file comment). InputError for invalid options.
QuasiPolynomialRootResult QuasiPolynomialRootAtFrequency(
    const QuasiPolynomial& q, double omega, double sigma_start, double gain_start,
    const QuasiPolynomialNewtonOptions& options = {});

/// Newton in (omega, K) on F(sigma + j omega, K) = 0 at the fixed sigma from (omega_start,
/// gain_start): the gain at which a root crosses the vertical line Re s = sigma, and where. As
/// QuasiPolynomialRootAtFrequency with the roles of the coordinates exchanged (dF/domega = j F_s);
/// it stops when |d omega| <= step_rel max(|s|, 1) and |dK| <= step_rel |K|.
QuasiPolynomialRootResult QuasiPolynomialRootAtAbscissa(
    const QuasiPolynomial& q, double sigma, double omega_start, double gain_start,
    const QuasiPolynomialNewtonOptions& options = {});

/// The stop rule of Newton in s: |step| <= step_rel max(|s|, 1), s the iterate after the step.
/// For callers that iterate on their own characteristic function (1 + L(s) of a sparse loop).
bool NewtonStepConverged(Complex step, Complex s, double step_rel);

/// |a + b| / (|a| + |b|): the relative residual of the sum a + b (0 when a = b = 0; NaN when a
/// or b is not finite). For F = D + K N e^(-sT): a = D, b = K N e^(-sT); for 1 + L: a = 1, b = L.
double RelativeResidual(Complex a, Complex b);

}  // namespace locus
