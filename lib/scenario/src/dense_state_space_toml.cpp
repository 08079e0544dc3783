#include "dense_state_space_toml.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <limits>
#include <set>
#include <vector>

#include "locus/core/format.hpp"
#include "locus/core/limits.hpp"
#include "locus/model/state_space.hpp"
#include "locus/model/tolerances.hpp"
#include "locus/scenario/tolerances.hpp"

namespace locus::detail {
namespace {

const std::string kPrefix = "model.state_space.";
constexpr double kInf = std::numeric_limits<double>::infinity();

double Entry(const toml::node& node, const std::string& key, const TomlFail& fail) {
  double v = 0.0;
  if (const auto* i = node.as_integer()) {
    v = static_cast<double>(i->get());
  } else if (const auto* f = node.as_floating_point()) {
    v = f->get();
  } else {
    fail(node, key, "expected a number");
  }
  if (!std::isfinite(v)) fail(node, key, "expected a finite number, got " + locus::Format(v));
  return v;
}

// A flat array of numbers, or (as_rows) an array of one-number rows / one row of numbers.
std::vector<double> Vector(const toml::node& node, const std::string& key, const TomlFail& fail) {
  const auto* arr = node.as_array();
  if (arr == nullptr || arr->empty()) fail(node, key, "expected a non-empty array of numbers");
  std::vector<double> out;
  if (arr->size() == 1 && arr->get(0)->as_array() != nullptr) {  // C as one row [[c1, ..., cn]]
    const auto* row = arr->get(0)->as_array();
    for (std::size_t j = 0; j < row->size(); ++j) {
      out.push_back(Entry(*row->get(j), key + "[0][" + std::to_string(j) + "]", fail));
    }
    return out;
  }
  for (std::size_t i = 0; i < arr->size(); ++i) {
    const toml::node& e = *arr->get(i);
    if (const auto* row = e.as_array()) {  // B as rows [[b1], [b2], ...]
      if (row->size() != 1) {
        fail(e, key + "[" + std::to_string(i) + "]",
             "expected one number per row (a single-input, single-output model)");
      }
      out.push_back(Entry(*row->get(0), key + "[" + std::to_string(i) + "][0]", fail));
    } else {
      out.push_back(Entry(e, key + "[" + std::to_string(i) + "]", fail));
    }
  }
  return out;
}

}  // namespace

bool IsDenseStateSpace(const toml::table& table) {
  const toml::node* a = table.get("a");
  return a != nullptr && a->as_array() != nullptr;
}

StateSpace ParseDenseStateSpace(const toml::table& t, const TomlFail& fail) {
  const std::set<std::string> known = {"a", "b", "c", "d", "delay_s"};
  for (const auto& [k, node] : t) {
    if (!known.contains(std::string(k.str()))) {
      fail(node, kPrefix + std::string(k.str()),
           "unknown key of an inline state space (valid: a, b, c, d, delay_s)");
    }
  }
  for (const char* key : {"b", "c"}) {
    if (!t.contains(key)) fail(t, kPrefix + key, "missing (A, B and C are needed)");
  }
  const toml::node& anode = *t.get("a");
  const auto* rows = anode.as_array();
  const std::size_t n = rows->size();
  if (n == 0) fail(anode, kPrefix + "a", "expected n rows of n numbers (n >= 1)");
  if (n > static_cast<std::size_t>(tol::kInlineStateSpaceMaxStates)) {
    fail(anode, kPrefix + "a",
         std::to_string(n) + " states: an inline state space has at most " +
             std::to_string(tol::kInlineStateSpaceMaxStates) +
             " (dense arithmetic); write A, B and C as Matrix Market files (a = \"A.mtx\", ...) "
             "for larger models");
  }
  Eigen::MatrixXd a(static_cast<Eigen::Index>(n), static_cast<Eigen::Index>(n));
  for (std::size_t i = 0; i < n; ++i) {
    const std::string rk = kPrefix + "a[" + std::to_string(i) + "]";
    const auto* row = rows->get(i)->as_array();
    if (row == nullptr || row->size() != n) {
      fail(*rows->get(i), rk,
           "expected a row of " + std::to_string(n) +
               " numbers (A is n x n, n = " + std::to_string(n) + " rows)");
    }
    for (std::size_t j = 0; j < n; ++j) {
      a(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(j)) =
          Entry(*row->get(j), rk + "[" + std::to_string(j) + "]", fail);
    }
  }
  auto column = [&](const char* key) {
    const toml::node& node = *t.get(key);
    const std::vector<double> v = Vector(node, kPrefix + key, fail);
    if (v.size() != n) {
      fail(node, kPrefix + key,
           "expected " + std::to_string(n) + " numbers (A has " + std::to_string(n) +
               " states), got " + std::to_string(v.size()));
    }
    return v;
  };
  const std::vector<double> bv = column("b");
  const std::vector<double> cv = column("c");
  Eigen::MatrixXd b(static_cast<Eigen::Index>(n), 1);
  Eigen::MatrixXd c(1, static_cast<Eigen::Index>(n));
  for (std::size_t i = 0; i < n; ++i) {
    b(static_cast<Eigen::Index>(i), 0) = bv[i];
    c(0, static_cast<Eigen::Index>(i)) = cv[i];
  }
  Eigen::MatrixXd d = Eigen::MatrixXd::Zero(1, 1);
  if (const toml::node* node = t.get("d")) d(0, 0) = Entry(*node, kPrefix + "d", fail);
  double delay = 0.0;
  if (const toml::node* node = t.get("delay_s")) {
    delay = Entry(*node, kPrefix + "delay_s", fail);
    if (delay < 0.0) fail(*node, kPrefix + "delay_s", "a delay must be >= 0");
    if (!limits::DelayInLimits(delay))
      fail(*node, kPrefix + "delay_s", limits::DelayLimitMessage());
  }
  return StateSpace(a, b, c, d, delay);
}

std::string DenseConversionProblem(const StateSpace& g, Zpk* zpk) {
  const int n = g.States();
  if (n > tol::kStateSpaceToTransferMaxStates) {
    return std::to_string(n) + " states: above " +
           std::to_string(tol::kStateSpaceToTransferMaxStates) +
           ", the conversion to a transfer function loses too many digits";
  }
  // The form the scenario keeps: zeros, poles and gain (their roots computed once here).
  *zpk = g.ToTransferFunction().ToZpk();
  const TransferFunction tf =
      TransferFunction::FromZpk(zpk->zeros, zpk->poles, zpk->gain, zpk->delay_s);
  // The check grid: a decade beyond the eigenvalues' magnitudes on both sides.
  double lo = kInf, hi = 0.0;
  for (const Complex& p : g.Poles()) {
    if (std::abs(p) > 0.0) {
      lo = std::min(lo, std::abs(p));
      hi = std::max(hi, std::abs(p));
    }
  }
  if (!(hi > 0.0)) {
    lo = 1e-2;
    hi = 1e2;
  }
  lo /= 10.0;
  hi *= 10.0;
  const int points = std::max(
      2,
      static_cast<int>(std::ceil(std::log10(hi / lo) * tol::kDenseConversionPointsPerDecade)) + 1);
  std::vector<double> w;
  for (int i = 0; i < points; ++i) w.push_back(lo * std::pow(hi / lo, double(i) / (points - 1)));
  const std::vector<Complex> direct = DenseFrequencyEvaluator(g).Responses(w);
  double peak = 0.0;
  for (const Complex& z : direct) {
    if (std::isfinite(std::abs(z))) peak = std::max(peak, std::abs(z));
  }
  double worst = 0.0, worst_w = 0.0;
  for (std::size_t i = 0; i < w.size(); ++i) {
    if (!std::isfinite(std::abs(direct[i]))) continue;  // on a pole
    const Complex via = tf.FrequencyResponse(w[i]);
    const double err =
        std::abs(via - direct[i]) / (std::abs(direct[i]) + tol::kDenseConversionFloor * peak);
    if (!(err <= worst)) {
      worst = err;
      worst_w = w[i];
    }
  }
  if (!(worst <= tol::kDenseConversionRelTol)) {
    return "the conversion to a transfer function is ill-conditioned: its response differs from "
           "C (jwI - A)^-1 B + D by " +
           locus::Format(worst, 3) + " (relative) at " + locus::Format(worst_w, 4) +
           " rad/s, above " + locus::Format(tol::kDenseConversionRelTol);
  }
  return "";
}

}  // namespace locus::detail
