#include "locus/model/state_space.hpp"

#include <cmath>
#include <limits>
#include <string>

#include "locus/core/detail/eigenvalues.hpp"
#include "locus/core/error.hpp"
#include "locus/model/tolerances.hpp"

namespace locus {

namespace {

using Eigen::MatrixXd;

std::string Dims(const MatrixXd& m) {
  return std::to_string(m.rows()) + "x" + std::to_string(m.cols());
}

void CheckFinite(const MatrixXd& m, const char* name) {
  if (!m.allFinite()) {
    throw InputError({.input = "StateSpace", .key = name},
                     std::string(name) + " has a non-finite entry");
  }
}

// Characteristic polynomial det(sI - M) from the eigenvalues.
Polynomial CharPoly(const MatrixXd& m) {
  if (m.rows() == 0) return Polynomial::Constant(1.0);
  std::vector<Complex> roots;
  if (!detail::Eigenvalues(m, &roots)) {
    throw NumericalError("state space: the eigenvalues of a " + Dims(m) +
                         " matrix did not converge");
  }
  return Polynomial::FromRoots(roots);
}

}  // namespace

StateSpace::StateSpace() : a_(0, 0), b_(0, 1), c_(1, 0), d_(MatrixXd::Zero(1, 1)) {}

StateSpace::StateSpace(MatrixXd a, MatrixXd b, MatrixXd c, MatrixXd d, double delay_s)
    : a_(std::move(a)), b_(std::move(b)), c_(std::move(c)), d_(std::move(d)), delay_s_(delay_s) {
  const InputLocation where{.input = "StateSpace"};
  if (a_.rows() != a_.cols()) throw InputError(where, "A must be square, is " + Dims(a_));
  const Eigen::Index n = a_.rows();
  if (b_.cols() != 1 || c_.rows() != 1 || d_.rows() != 1 || d_.cols() != 1) {
    throw InputError(where, "one input and one output are supported: B " + Dims(b_) + ", C " +
                                Dims(c_) + ", D " + Dims(d_) + " (need nx1, 1xn, 1x1)");
  }
  if (b_.rows() != n || c_.cols() != n) {
    throw InputError(where, "A is " + Dims(a_) + " but B is " + Dims(b_) + " and C " + Dims(c_));
  }
  CheckFinite(a_, "A");
  CheckFinite(b_, "B");
  CheckFinite(c_, "C");
  CheckFinite(d_, "D");
  if (!std::isfinite(delay_s_) || delay_s_ < 0.0) {
    throw InputError({.input = "StateSpace", .key = "delay_s"},
                     "the input delay must be finite and >= 0 s");
  }
}

StateSpace StateSpace::FromTransferFunction(const TransferFunction& g) {
  g.RequireProper("StateSpace::FromTransferFunction");
  const Polynomial& den = g.Den();
  const int n = den.Degree();
  const double lead = den.Leading();
  MatrixXd a = MatrixXd::Zero(n, n), b = MatrixXd::Zero(n, 1), c(1, n), d(1, 1);
  const double dd = g.Num()[n] / lead;
  d(0, 0) = dd;
  for (int i = 0; i + 1 < n; ++i) a(i, i + 1) = 1.0;
  for (int k = 0; k < n; ++k) {
    const double ak = den[k] / lead;
    if (n > 0) a(n - 1, k) = -ak;
    c(0, k) = g.Num()[k] / lead - dd * ak;
  }
  if (n > 0) b(n - 1, 0) = 1.0;
  return StateSpace(a, b, c, d, g.Delay());
}

TransferFunction StateSpace::ToTransferFunction() const {
  if (States() > tol::kStateSpaceToTransferMaxStates) {
    throw InputError({.input = "StateSpace::ToTransferFunction"},
                     std::to_string(States()) + " states: the conversion is limited to " +
                         std::to_string(tol::kStateSpaceToTransferMaxStates) +
                         " (coefficients lose accuracy); use the frequency response instead");
  }
  const Polynomial den = CharPoly(a_);
  const Polynomial closed = CharPoly(a_ - b_ * c_);
  const Polynomial num = (closed - den) + d_(0, 0) * den;
  return TransferFunction(num, den, delay_s_);
}

std::vector<Complex> StateSpace::Poles() const {
  if (States() == 0) return {};
  std::vector<Complex> values;
  if (!detail::Eigenvalues(a_, &values))
    throw NumericalError("state space: eigenvalues did not converge");
  return values;
}

Complex StateSpace::FrequencyResponse(double omega_rad_s) const {
  const Eigen::Index n = a_.rows();
  const Complex delay = std::exp(Complex(0.0, -omega_rad_s * delay_s_));
  if (n == 0) return d_(0, 0) * delay;
  Eigen::MatrixXcd m = -a_.cast<Complex>();
  m.diagonal().array() += Complex(0.0, omega_rad_s);
  const Eigen::VectorXcd x = m.partialPivLu().solve(b_.cast<Complex>());
  return ((c_.cast<Complex>() * x)(0, 0) + d_(0, 0)) * delay;
}

StateSpace StateSpace::WithDelay(double delay_s) const {
  return StateSpace(a_, b_, c_, d_, delay_s);
}

DenseFrequencyEvaluator::DenseFrequencyEvaluator(const StateSpace& g)
    : d_(g.D()(0, 0)), delay_s_(g.Delay()) {
  if (g.States() == 0) return;
  Eigen::HessenbergDecomposition<MatrixXd> hd(g.A());
  h_ = hd.matrixH();
  const MatrixXd q = hd.matrixQ();
  qb_ = q.transpose() * g.B();
  cq_ = g.C() * q;
}

Complex DenseFrequencyEvaluator::Response(double omega_rad_s) const {
  const Complex delay = std::exp(Complex(0.0, -omega_rad_s * delay_s_));
  const Eigen::Index n = h_.rows();
  if (n == 0) return d_ * delay;
  // (j w I - H) z = Q^T B: Gaussian elimination with partial pivoting between adjacent rows
  // (only the subdiagonal is eliminated), then back substitution.
  Eigen::MatrixXcd m = -h_.cast<Complex>();
  m.diagonal().array() += Complex(0.0, omega_rad_s);
  Eigen::VectorXcd z = qb_.cast<Complex>();
  for (Eigen::Index k = 0; k + 1 < n; ++k) {
    if (std::abs(m(k + 1, k)) > std::abs(m(k, k))) {
      m.row(k).tail(n - k).swap(m.row(k + 1).tail(n - k));
      std::swap(z(k), z(k + 1));
    }
    if (m(k + 1, k) == Complex(0.0)) continue;
    const Complex f = m(k + 1, k) / m(k, k);
    m.row(k + 1).tail(n - k - 1) -= f * m.row(k).tail(n - k - 1);
    z(k + 1) -= f * z(k);
  }
  for (Eigen::Index k = n - 1; k >= 0; --k) {
    Complex acc(0.0);
    for (Eigen::Index j = k + 1; j < n; ++j) acc += m(k, j) * z(j);
    if (m(k, k) == Complex(0.0)) {
      const double inf = std::numeric_limits<double>::infinity();
      return {inf, inf};
    }
    z(k) = (z(k) - acc) / m(k, k);
  }
  return ((cq_.cast<Complex>() * z)(0, 0) + d_) * delay;
}

std::vector<Complex> DenseFrequencyEvaluator::Responses(
    const std::vector<double>& omega_rad_s) const {
  std::vector<Complex> out;
  out.reserve(omega_rad_s.size());
  for (double w : omega_rad_s) out.push_back(Response(w));
  return out;
}

StateSpace Series(const StateSpace& g1, const StateSpace& g2) {
  const Eigen::Index n1 = g1.States(), n2 = g2.States();
  MatrixXd a = MatrixXd::Zero(n1 + n2, n1 + n2);
  a.topLeftCorner(n1, n1) = g1.A();
  a.bottomRightCorner(n2, n2) = g2.A();
  a.bottomLeftCorner(n2, n1) = g2.B() * g1.C();
  MatrixXd b(n1 + n2, 1);
  b << g1.B(), g2.B() * g1.D();
  MatrixXd c(1, n1 + n2);
  c << g2.D() * g1.C(), g2.C();
  return StateSpace(a, b, c, g2.D() * g1.D(), g1.Delay() + g2.Delay());
}

StateSpace Series(const StateSpace& first, const TransferFunction& second) {
  return Series(first, StateSpace::FromTransferFunction(second));
}

StateSpace Series(const TransferFunction& first, const StateSpace& second) {
  return Series(StateSpace::FromTransferFunction(first), second);
}

StateSpace Feedback(const StateSpace& g, const StateSpace& h, int sign) {
  if (g.Delay() > 0.0 || h.Delay() > 0.0) {
    throw InputError({.input = "Feedback"},
                     "a delay inside a feedback loop has no finite state-space realisation: "
                     "substitute a Pade approximant first");
  }
  if (sign != 1 && sign != -1) throw InputError({.input = "Feedback"}, "sign must be -1 or +1");
  const double sg = sign;
  const double d1 = g.D()(0, 0), d2 = h.D()(0, 0);
  const double den = 1.0 - sg * d1 * d2;
  if (den == 0.0) {
    throw InputError({.input = "Feedback"},
                     "1 - sign D_g D_h = 0: the algebraic loop has no solution");
  }
  const double s = 1.0 / den;
  const Eigen::Index n1 = g.States(), n2 = h.States();
  // e = s (r + sign C2 x2 + sign D2 C1 x1), y = C1 x1 + D1 e,
  // x1' = A1 x1 + B1 e, x2' = A2 x2 + B2 y.
  MatrixXd ex(1, n1 + n2), er(1, 1);
  ex << s * sg * d2 * g.C(), s * sg * h.C();
  er(0, 0) = s;
  MatrixXd cy(1, n1 + n2);
  cy << g.C(), MatrixXd::Zero(1, n2);
  cy += d1 * ex;
  const double dy = d1 * s;
  MatrixXd a = MatrixXd::Zero(n1 + n2, n1 + n2);
  a.topLeftCorner(n1, n1) = g.A();
  a.bottomRightCorner(n2, n2) = h.A();
  a.topRows(n1) += g.B() * ex;
  a.bottomRows(n2) += h.B() * cy;
  MatrixXd b(n1 + n2, 1);
  b << g.B() * s, h.B() * dy;
  MatrixXd d(1, 1);
  d(0, 0) = dy;
  return StateSpace(a, b, cy, d);
}

StateSpace Feedback(const StateSpace& g, const TransferFunction& h, int sign) {
  return Feedback(g, StateSpace::FromTransferFunction(h), sign);
}

}  // namespace locus
