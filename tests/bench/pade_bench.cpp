// Pade approximants of orders 10 and 30: locus::Pade (extended-precision coefficients and
// certified roots, plus the accurate band) against a plain baseline in the same run: the
// coefficients by the recurrence in double and the eigenvalues of their unscaled, unbalanced
// companion matrix (Eigen), no polishing. Before timing, both (and a double-only variant with a
// scaled companion matrix) are compared with the 50-digit poles of tests/data/pade_poles.csv
// (T = 1, so x = s): the printed table and the max_rel_err counters say how many digits each
// keeps.
//
// Run: build/<preset>/bin/pade_bench [--benchmark_min_time=0.2]
// The data directory is $LOCUS_TEST_DATA_DIR, else tests/data next to this source file.
#include <benchmark/benchmark.h>

#include <Eigen/Eigenvalues>
#include <cmath>
#include <complex>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

#include "locus/delay/pade.hpp"

namespace {

using Complex = std::complex<double>;

// The baseline: c_{k+1} = c_k (N-k) / ((2N-k)(k+1)) in double, monic companion matrix,
// Eigen's EigenSolver as it comes.
std::vector<Complex> BaselinePoles(int n) {
  std::vector<double> c(static_cast<std::size_t>(n) + 1);
  c[0] = 1.0;
  for (int k = 0; k < n; ++k) {
    c[static_cast<std::size_t>(k) + 1] =
        c[static_cast<std::size_t>(k)] * (n - k) / ((2.0 * n - k) * (k + 1));
  }
  Eigen::MatrixXd companion = Eigen::MatrixXd::Zero(n, n);
  for (int k = 0; k < n; ++k) {
    companion(k, n - 1) = -c[static_cast<std::size_t>(k)] / c.back();
    if (k > 0) companion(k, k - 1) = 1.0;
  }
  const Eigen::VectorXcd eig = Eigen::EigenSolver<Eigen::MatrixXd>(companion, false).eigenvalues();
  return std::vector<Complex>(eig.data(), eig.data() + eig.size());
}

// A careful double-only variant: the same double coefficients, the companion matrix of
// P(rho y) with rho = (c_0/c_N)^(1/N) (entries of moderate size), no polishing.
std::vector<Complex> ScaledBaselinePoles(int n) {
  std::vector<double> c(static_cast<std::size_t>(n) + 1);
  c[0] = 1.0;
  for (int k = 0; k < n; ++k) {
    c[static_cast<std::size_t>(k) + 1] =
        c[static_cast<std::size_t>(k)] * (n - k) / ((2.0 * n - k) * (k + 1));
  }
  const double rho = std::pow(c[0] / c.back(), 1.0 / n);
  Eigen::MatrixXd companion = Eigen::MatrixXd::Zero(n, n);
  for (int k = 0; k < n; ++k) {
    companion(k, n - 1) = -c[static_cast<std::size_t>(k)] * std::pow(rho, k - n) / c.back();
    if (k > 0) companion(k, k - 1) = 1.0;
  }
  const Eigen::VectorXcd eig = Eigen::EigenSolver<Eigen::MatrixXd>(companion, false).eigenvalues();
  std::vector<Complex> out;
  for (int k = 0; k < n; ++k) out.push_back(eig[k] * rho);
  return out;
}

std::string DataDir() {
  if (const char* env = std::getenv("LOCUS_TEST_DATA_DIR")) return env;
  return (std::filesystem::path(__FILE__).parent_path().parent_path() / "data").string();
}

// The [N/N] poles of the reference file.
std::vector<std::complex<long double>> ReferencePoles(int n) {
  std::ifstream in(DataDir() + "/pade_poles.csv");
  std::vector<std::complex<long double>> out;
  std::string line;
  std::getline(in, line);
  while (std::getline(in, line)) {
    std::vector<std::string> cell;
    std::stringstream ss(line);
    std::string c;
    while (std::getline(ss, c, ',')) cell.push_back(c);
    if (cell.size() == 6 && std::stoi(cell[0]) == n && std::stoi(cell[1]) == n &&
        cell[2] == "pole") {
      out.emplace_back(std::stold(cell[4]), std::stold(cell[5]));
    }
  }
  return out;
}

// Largest relative distance from a reference pole to its nearest computed pole (NaN when the
// reference is missing).
double MaxRelativeError(const std::vector<Complex>& computed, int n) {
  const auto ref = ReferencePoles(n);
  if (ref.empty() || computed.size() != ref.size()) return std::nan("");
  double worst = 0.0;
  for (const auto& z : ref) {
    long double best = std::numeric_limits<long double>::infinity();
    for (const auto& w : computed)
      best = std::min(best, std::abs(std::complex<long double>(w) - z));
    worst = std::max(worst, static_cast<double>(best / std::abs(z)));
  }
  return worst;
}

double Digits(double relative_error) {
  return relative_error > 0 ? std::max(0.0, -std::log10(relative_error)) : 16.0;
}

void BM_PadeLocus(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  for (auto _ : state) {
    locus::PadeApproximant p = locus::Pade(1.0, n);
    benchmark::DoNotOptimize(p);
  }
  state.counters["max_rel_err"] = MaxRelativeError(locus::Pade(1.0, n).poles, n);
}

void BM_PadeBaseline(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  for (auto _ : state) {
    std::vector<Complex> poles = BaselinePoles(n);
    benchmark::DoNotOptimize(poles);
  }
  state.counters["max_rel_err"] = MaxRelativeError(BaselinePoles(n), n);
}

void BM_PadeScaledBaseline(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  for (auto _ : state) {
    std::vector<Complex> poles = ScaledBaselinePoles(n);
    benchmark::DoNotOptimize(poles);
  }
  state.counters["max_rel_err"] = MaxRelativeError(ScaledBaselinePoles(n), n);
}

BENCHMARK(BM_PadeLocus)->Arg(10)->Arg(30)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_PadeBaseline)->Arg(10)->Arg(30)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_PadeScaledBaseline)->Arg(10)->Arg(30)->Unit(benchmark::kMicrosecond);

}  // namespace

int main(int argc, char** argv) {
  std::printf("Pade [N/N] poles vs 50-digit mpmath values (%s/pade_poles.csv), T = 1\n",
              DataDir().c_str());
  std::printf("(max over the poles of |reference - nearest computed| / |reference|)\n");
  std::printf("%6s  %24s  %24s  %24s\n", "order", "locus", "baseline (unscaled)",
              "scaled companion");
  for (int n : {5, 10, 15, 20, 25, 30, 35, 40}) {
    const double ours = MaxRelativeError(locus::Pade(1.0, n).poles, n);
    const double base = MaxRelativeError(BaselinePoles(n), n);
    const double scaled = MaxRelativeError(ScaledBaselinePoles(n), n);
    std::printf("%6d  %13.2e (%4.1f dig)  %13.2e (%4.1f dig)  %13.2e (%4.1f dig)\n", n, ours,
                Digits(ours), base, Digits(base), scaled, Digits(scaled));
  }
  std::printf("\n");
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
