// SparseLoop::EvaluateAt (sparse_loop.hpp): L(s) and dL/ds at a complex s, by KLU with the
// solve refined as the frequency response is (sparse_refine.hpp).
#include <cmath>
#include <vector>

#include "locus/core/error.hpp"
#include "locus/core/format.hpp"
#include "locus/sparse/sparse_loop.hpp"
#include "locus/sparse/tolerances.hpp"
#include "sparse_klu.hpp"
#include "sparse_refine.hpp"

namespace locus {

SparseLoop::ValueAt SparseLoop::EvaluateAt(Complex s) const {
  const SparseStateSpace& g = plant_;
  const int n = g.States();
  const auto un = static_cast<std::size_t>(n);
  const detail::SparseMatrixC pattern = detail::PencilPattern(g);
  klu_common common;
  klu_defaults(&common);
  klu_symbolic* symbolic = klu_analyze(n, const_cast<int*>(pattern.outerIndexPtr()),
                                       const_cast<int*>(pattern.innerIndexPtr()), &common);
  if (symbolic == nullptr) {
    throw NumericalError("KLU could not analyse sE - A (status " + std::to_string(common.status) +
                         ")");
  }
  struct FreeSymbolic {
    klu_symbolic** s;
    klu_common* c;
    ~FreeSymbolic() { klu_free_symbolic(s, c); }
  } free_symbolic{&symbolic, &common};
  detail::NumericFactor factor(symbolic, pattern);
  const Complex* z = pattern.valuePtr();
  // Z = -A + jE slot by slot: sE - A = Re Z + s Im Z.
  if (!factor.Factor([&](std::size_t k) { return z[k].real() + s * z[k].imag(); })) {
    throw NumericalError("sE - A is singular at s = " + locus::Format(s) + " (an open-loop pole)");
  }
  std::vector<double> buffer(2 * un, 0.0);
  for (std::size_t i = 0; i < un; ++i) buffer[2 * i] = g.B()(static_cast<Eigen::Index>(i));
  factor.Solve(&buffer, n);
  std::vector<Complex> x(un), r;
  for (std::size_t i = 0; i < un; ++i) x[i] = Complex(buffer[2 * i], buffer[2 * i + 1]);
  std::vector<int> c_nz;
  const double* c = g.C().data();
  for (int i = 0; i < n; ++i) {
    if (c[i] != 0.0) c_nz.push_back(i);
  }
  const detail::PencilRows rows(pattern);
  const detail::RefineOutcome outcome =
      detail::RefineSolve(&factor, rows, s, g.B().data(), nullptr, c_nz, c, &x, &buffer, &r);
  // y = (sE - A)^-1 E x, refined the same way, dG/ds = -C y.
  Eigen::VectorXcd xv(n);
  for (int i = 0; i < n; ++i) xv(i) = x[static_cast<std::size_t>(i)];
  const Eigen::VectorXcd ex = g.HasDescriptor() ? Eigen::VectorXcd(g.E().cast<Complex>() * xv) : xv;
  const Eigen::VectorXd ex_re = ex.real(), ex_im = ex.imag();
  for (std::size_t i = 0; i < un; ++i) {
    buffer[2 * i] = ex_re(static_cast<Eigen::Index>(i));
    buffer[2 * i + 1] = ex_im(static_cast<Eigen::Index>(i));
  }
  factor.Solve(&buffer, n);
  std::vector<Complex> y(un);
  for (std::size_t i = 0; i < un; ++i) y[i] = Complex(buffer[2 * i], buffer[2 * i + 1]);
  detail::RefineSolve(&factor, rows, s, ex_re.data(), ex_im.data(), c_nz, c, &y, &buffer, &r);
  const Complex cy = detail::CompensatedDot(c_nz, c, y.data());
  const Complex plant_delay = std::exp(-s * g.Delay());
  const Complex gv = detail::CompensatedDot(c_nz, c, x.data()) + g.D();
  const Complex gd = -cy;
  const Complex gfull = gv * plant_delay;
  const Complex gfull_d = (gd - g.Delay() * gv) * plant_delay;
  const TransferFunction& f = factor_;
  const Complex num = f.Num().Evaluate(s), den = f.Den().Evaluate(s);
  const Complex dnum = f.Num().Derivative().Evaluate(s), dden = f.Den().Derivative().Evaluate(s);
  const Complex fd_delay = std::exp(-s * f.Delay());
  const Complex fv = num / den * fd_delay;
  const Complex fd = (dnum * den - num * dden) / (den * den) * fd_delay - f.Delay() * fv;
  ValueAt out;
  out.value = fv * gfull;
  out.derivative = fd * gfull + fv * gfull_d;
  out.relative_error = outcome.estimate;
  out.converged = outcome.converged;
  return out;
}

}  // namespace locus
