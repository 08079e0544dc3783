// Realisation, zero-order-hold discretization, stationary variance and random numbers of the
// simulation unit (see sim_detail.hpp).
#include <unsupported/Eigen/MatrixFunctions>

#include <cmath>
#include <numbers>

#include "locus/core/error.hpp"
#include "locus/core/tolerances.hpp"
#include "sim_detail.hpp"

namespace locus::sim::detail {
namespace {

/// A monic factor of degree 1 (c = {c0}) or 2 (c = {c0, c1}): s + c0 or s^2 + c1 s + c0.
struct MonicFactor {
  std::vector<double> c;
  int Degree() const { return static_cast<int>(c.size()); }
};

bool IsReal(Complex z) {
  return std::abs(z.imag()) <= tol::kRealRoot * std::abs(z);
}

/// Quadratics for the complex pairs (upper member only), then the real roots as degree-1
/// factors, in the order found.
void Factor(const std::vector<Complex>& roots, std::vector<MonicFactor>* quadratics,
            std::vector<double>* reals) {
  for (const Complex& r : roots) {
    if (IsReal(r)) {
      reals->push_back(r.real());
    } else if (r.imag() > 0.0) {
      quadratics->push_back({{std::norm(r), -2.0 * r.real()}});
    }
  }
}

ContinuousSystem Section(const std::vector<double>& den_monic, const std::vector<double>& num) {
  // den_monic: ascending coefficients without the leading 1 (size 1 or 2); num: ascending, of
  // degree <= den's.
  const int n = static_cast<int>(den_monic.size());
  ContinuousSystem s;
  auto coef = [&](int k) { return k < static_cast<int>(num.size()) ? num[k] : 0.0; };
  s.D = coef(n);
  s.A = Eigen::MatrixXd::Zero(n, n);
  s.B = Eigen::VectorXd::Zero(n);
  s.C = Eigen::RowVectorXd::Zero(n);
  for (int i = 0; i + 1 < n; ++i) s.A(i, i + 1) = 1.0;
  for (int i = 0; i < n; ++i) {
    s.A(n - 1, i) = -den_monic[i];
    s.C(i) = coef(i) - den_monic[i] * s.D;
  }
  s.B(n - 1) = 1.0;
  return s;
}

/// b after a: u -> a -> b.
ContinuousSystem SeriesConnect(const ContinuousSystem& a, const ContinuousSystem& b) {
  const int na = a.Order();
  const int nb = b.Order();
  ContinuousSystem s;
  s.A = Eigen::MatrixXd::Zero(na + nb, na + nb);
  s.B = Eigen::VectorXd::Zero(na + nb);
  s.C = Eigen::RowVectorXd::Zero(na + nb);
  s.A.topLeftCorner(na, na) = a.A;
  s.A.bottomRightCorner(nb, nb) = b.A;
  s.A.bottomLeftCorner(nb, na) = b.B * a.C;
  s.B.head(na) = a.B;
  s.B.tail(nb) = b.B * a.D;
  s.C.head(na) = b.D * a.C;
  s.C.tail(nb) = b.C;
  s.D = b.D * a.D;
  return s;
}

std::vector<double> Multiply(const std::vector<double>& p, const std::vector<double>& q) {
  std::vector<double> r(p.size() + q.size() - 1, 0.0);
  for (std::size_t i = 0; i < p.size(); ++i) {
    for (std::size_t j = 0; j < q.size(); ++j) r[i + j] += p[i] * q[j];
  }
  return r;
}

}  // namespace

ContinuousSystem Realize(const TransferFunction& g, const std::string& what) {
  g.RequireProper(what);
  ContinuousSystem sys;
  sys.A = Eigen::MatrixXd::Zero(0, 0);
  sys.B = Eigen::VectorXd::Zero(0);
  sys.C = Eigen::RowVectorXd::Zero(0);
  if (g.Num().IsZero()) {
    sys.D = 0.0;
    return sys;
  }
  const Zpk zpk = g.ToZpk();
  if (!zpk.converged) {
    throw NumericalError(what + ": the poles and zeros of " + g.ToString() +
                         " did not meet the root accuracy test; cannot realise it");
  }
  sys.poles = zpk.poles;
  std::vector<MonicFactor> pole_quadratics, zero_quadratics;
  std::vector<double> pole_reals, zero_reals;
  Factor(zpk.poles, &pole_quadratics, &pole_reals);
  Factor(zpk.zeros, &zero_quadratics, &zero_reals);

  // Sections: complex pole pairs, then real poles two at a time, then one single real pole.
  struct SectionSpec {
    std::vector<double> den;       // monic, without the leading 1
    std::vector<double> num{1.0};  // product of the assigned monic zero factors
    int free_slots = 0;
  };
  std::vector<SectionSpec> sections;
  for (const MonicFactor& q : pole_quadratics) sections.push_back({q.c, {1.0}, 2});
  for (std::size_t i = 0; i + 1 < pole_reals.size(); i += 2) {
    const double p1 = pole_reals[i];
    const double p2 = pole_reals[i + 1];
    sections.push_back({{p1 * p2, -(p1 + p2)}, {1.0}, 2});
  }
  if (pole_reals.size() % 2 == 1) sections.push_back({{-pole_reals.back()}, {1.0}, 1});
  // Zeros: complex pairs into sections with two free slots, then real zeros anywhere free.
  std::size_t next = 0;
  for (const MonicFactor& q : zero_quadratics) {
    while (next < sections.size() && sections[next].free_slots < 2) ++next;
    LOCUS_ASSERT(next < sections.size(), "a proper function has room for its zero pairs");
    sections[next].num = Multiply(sections[next].num, {q.c[0], q.c[1], 1.0});
    sections[next].free_slots -= 2;
  }
  for (double z : zero_reals) {
    std::size_t i = 0;
    while (i < sections.size() && sections[i].free_slots < 1) ++i;
    LOCUS_ASSERT(i < sections.size(), "a proper function has room for its real zeros");
    sections[i].num = Multiply(sections[i].num, {-z, 1.0});
    sections[i].free_slots -= 1;
  }
  sys.D = 1.0;
  for (const SectionSpec& s : sections) sys = SeriesConnect(sys, Section(s.den, s.num));
  sys.poles = zpk.poles;
  sys.C *= zpk.gain;
  sys.D *= zpk.gain;
  return sys;
}

DiscreteSystem ZeroOrderHold(const ContinuousSystem& sys, double dt) {
  const int n = sys.Order();
  DiscreteSystem d;
  d.C = sys.C;
  d.D = sys.D;
  if (n == 0) {
    d.Phi = Eigen::MatrixXd::Zero(0, 0);
    d.Gamma = Eigen::VectorXd::Zero(0);
    return d;
  }
  Eigen::MatrixXd m = Eigen::MatrixXd::Zero(n + 1, n + 1);
  m.topLeftCorner(n, n) = sys.A * dt;
  m.topRightCorner(n, 1) = sys.B * dt;
  const Eigen::MatrixXd e = m.exp();
  if (!e.allFinite()) {
    throw NumericalError("the matrix exponential of a block of order " + std::to_string(n) +
                         " with step " + std::to_string(dt) + " s is not finite");
  }
  d.Phi = e.topLeftCorner(n, n);
  d.Gamma = e.topRightCorner(n, 1);
  return d;
}

double StationaryVariance(const DiscreteSystem& sys) {
  const int n = sys.Order();
  if (n == 0) return sys.D * sys.D;
  Eigen::MatrixXd a = sys.Phi;
  Eigen::MatrixXd q = sys.Gamma * sys.Gamma.transpose();
  const Eigen::VectorXcd eig = a.eigenvalues();
  if (eig.cwiseAbs().maxCoeff() >= 1.0) {
    throw NumericalError(
        "the remnant filter is not stable after discretization (an eigenvalue "
        "of Phi has modulus >= 1): no stationary variance");
  }
  for (int j = 0; j < 200; ++j) {
    const Eigen::MatrixXd add = a * q * a.transpose();
    q += add;
    a = a * a;
    if (add.cwiseAbs().maxCoeff() <= tol::kEps * q.cwiseAbs().maxCoeff() &&
        a.cwiseAbs().maxCoeff() < 1e-8) {
      break;
    }
  }
  return (sys.C * q * sys.C.transpose())(0, 0) + sys.D * sys.D;
}

double Random::Uniform() {
  return static_cast<double>(engine_() >> 11) * 0x1.0p-53;
}

double Random::Normal() {
  if (has_spare_) {
    has_spare_ = false;
    return spare_;
  }
  const double u1 = Uniform();
  const double u2 = Uniform();
  const double r = std::sqrt(-2.0 * std::log(1.0 - u1));
  const double angle = 2.0 * std::numbers::pi * u2;
  spare_ = r * std::sin(angle);
  has_spare_ = true;
  return r * std::cos(angle);
}

}  // namespace locus::sim::detail
