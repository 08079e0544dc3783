// Response-based Bode and margins of sparse loops (SparseLoop): closed forms, agreement with the
// transfer-function path on small models, the Nyquist count with P from the model, a
// 10,000-state pilot/vehicle loop (timing printed, not asserted), Matrix Market input.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <stdexcept>
#include <vector>

#include "locus/core/error.hpp"
#include "locus/frequency/margins.hpp"
#include "locus/frequency/tolerances.hpp"
#include "locus/scenario/sparse_model.hpp"
#include "locus/sparse/sparse_loop.hpp"
#include "locus/sparse/tolerances.hpp"

namespace locus {
namespace {

constexpr double kPi = std::numbers::pi;

TransferFunction Tf(std::vector<double> num_desc, std::vector<double> den_desc,
                    double delay = 0.0) {
  return TransferFunction(Polynomial::FromDescending(num_desc),
                          Polynomial::FromDescending(den_desc), delay);
}

SparseLoop LoopOf(const TransferFunction& g) {
  return SparseLoop(SparseStateSpace::FromTransferFunction(g));
}

// K / (s (s + 1) (s + 2)): phase crossover at sqrt(2) rad/s, gain margin 6 / K.
TEST(SparseMargins, ThirdOrderClosedForm) {
  const double k = 2.0;
  const MarginReport r = Margins(LoopOf(Tf({k}, {1, 3, 2, 0})));
  ASSERT_EQ(r.phase_crossovers.size(), 1u);
  EXPECT_NEAR(r.phase_crossovers[0].omega_rad_s, std::sqrt(2.0), 1e-10);
  EXPECT_NEAR(r.gain_margin, 6.0 / k, 1e-10);
  ASSERT_TRUE(r.closed_loop_stable.has_value());
  EXPECT_TRUE(*r.closed_loop_stable);
  // K = 8 > 6: unstable, two closed-loop poles in the right half-plane.
  const MarginReport u = Margins(LoopOf(Tf({8.0}, {1, 3, 2, 0})));
  ASSERT_TRUE(u.closed_loop_stable.has_value());
  EXPECT_FALSE(*u.closed_loop_stable);
  EXPECT_EQ(u.nyquist.closed_loop_rhp_poles.value_or(-1), 2);
}

// K exp(-sT)/s: gain crossover at K, PM = 90 deg - K T (deg), DM = pi/(2K) - T.
TEST(SparseMargins, IntegratorWithDelayClosedForm) {
  const double k = 1.5, t = 0.2;
  const MarginReport r = Margins(LoopOf(Tf({k}, {1, 0}, t)));
  ASSERT_EQ(r.gain_crossovers.size(), 1u);
  EXPECT_NEAR(r.gain_crossovers[0].omega_rad_s, k, 1e-11 * k);
  EXPECT_NEAR(r.phase_margin_deg, 90.0 - k * t * 180.0 / kPi, 1e-9);
  EXPECT_NEAR(r.delay_margin_s, kPi / (2.0 * k) - t, 1e-11);
  // Phase crossovers where k T... w T + pi/2 = pi + 2 pi j: w = (pi/2 + 2 pi j) / T.
  ASSERT_GE(r.phase_crossovers.size(), 2u);
  EXPECT_NEAR(r.phase_crossovers[0].omega_rad_s, (kPi / 2.0) / t, 1e-10 * (kPi / 2.0) / t);
  EXPECT_NEAR(r.phase_crossovers[1].omega_rad_s, (kPi / 2.0 + 2.0 * kPi) / t, 1e-9);
  ASSERT_TRUE(r.closed_loop_stable.has_value());
  EXPECT_TRUE(*r.closed_loop_stable);
}

// An unstable open loop: K/(s - 1) is stable in closed loop for K > 1 (pole 1 - K), P = 1.
TEST(SparseMargins, OpenLoopRightHalfPlanePoleCounted) {
  const MarginReport r = Margins(LoopOf(Tf({2.0}, {1, -1})));
  EXPECT_EQ(r.nyquist.open_loop_rhp_poles, 1);
  ASSERT_TRUE(r.closed_loop_stable.has_value()) << r.nyquist.reason;
  EXPECT_TRUE(*r.closed_loop_stable);
  const MarginReport u = Margins(LoopOf(Tf({0.5}, {1, -1})));
  ASSERT_TRUE(u.closed_loop_stable.has_value());
  EXPECT_FALSE(*u.closed_loop_stable);
}

// A 3-mass chain between walls with an integrating lead compensator and a delay: the
// response-based margins equal the transfer-function margins (a different algorithm: the
// certified roots-based search on chain.ToTransferFunction()).
TEST(SparseMargins, SmallChainEqualsTransferFunctionPath) {
  MassChainOptions o;
  o.masses = 3;
  o.damping_n_s_m = 0.2;
  const SparseStateSpace chain = MassChain(o);
  const TransferFunction lead = Tf({4.0, 8.0}, {0.05, 1.0, 0.0}, 0.05);
  const SparseLoop sparse(chain, lead);
  const TransferFunction dense = lead * chain.ToTransferFunction();
  MarginOptions mo;
  mo.omega_min_rad_s = 0.01;
  mo.omega_max_rad_s = 100.0;
  const MarginReport a = Margins(sparse, mo);
  const MarginReport b = Margins(dense, mo);
  ASSERT_FALSE(b.gain_crossovers.empty());
  ASSERT_EQ(a.gain_crossovers.size(), b.gain_crossovers.size());
  for (std::size_t i = 0; i < a.gain_crossovers.size(); ++i) {
    EXPECT_NEAR(a.gain_crossovers[i].omega_rad_s, b.gain_crossovers[i].omega_rad_s,
                1e-9 * b.gain_crossovers[i].omega_rad_s);
    EXPECT_NEAR(a.gain_crossovers[i].phase_margin_deg, b.gain_crossovers[i].phase_margin_deg, 1e-7);
  }
  // The response-based search lists the phase crossovers where |L| > kResponseTrackMagnitude.
  std::vector<PhaseCrossover> tracked;
  for (const auto& p : b.phase_crossovers) {
    if (p.magnitude > tol::kResponseTrackMagnitude) tracked.push_back(p);
  }
  ASSERT_EQ(a.phase_crossovers.size(), tracked.size());
  for (std::size_t i = 0; i < tracked.size(); ++i) {
    EXPECT_NEAR(a.phase_crossovers[i].omega_rad_s, tracked[i].omega_rad_s,
                1e-9 * tracked[i].omega_rad_s);
    EXPECT_NEAR(a.phase_crossovers[i].gain_margin_db, tracked[i].gain_margin_db, 1e-7);
  }
  EXPECT_NEAR(a.gain_margin_db, b.gain_margin_db, 1e-7);
  ASSERT_TRUE(a.closed_loop_stable.has_value()) << a.nyquist.reason;
  ASSERT_TRUE(b.closed_loop_stable.has_value());
  EXPECT_EQ(*a.closed_loop_stable, *b.closed_loop_stable);
  // Bode: the same magnitude and unwrapped phase on the response-based grid.
  BodeOptions bo;
  bo.omega_min_rad_s = 0.01;
  bo.omega_max_rad_s = 100.0;
  const BodeData bode = Bode(sparse, bo);
  const FrequencyEvaluator ev(dense);
  for (std::size_t i = 0; i < bode.omega_rad_s.size(); ++i) {
    const double w = bode.omega_rad_s[i];
    EXPECT_NEAR(bode.magnitude_db[i], ev.MagnitudeDb(w), 1e-9) << w;
    EXPECT_NEAR(bode.phase_deg[i], ev.PhaseDeg(w), 1e-7) << w;
  }
}

// Closed-loop poles nearest a point: shift-and-invert on the sparse closed loop against the
// dense eigenvalues of the same closed loop.
TEST(SparseMargins, ClosedLoopPolesNear) {
  MassChainOptions o;
  o.masses = 40;
  o.damping_n_s_m = 0.05;
  const SparseLoop loop(MassChain(o), Tf({30.0, 3.0}, {1.0, 10.0}));
  const SparseStateSpace cl = loop.ClosedLoop(1);
  const Eigen::MatrixXd a = cl.ToDense().A();
  Eigen::EigenSolver<Eigen::MatrixXd> es(a, false);
  const Complex sigma(-0.05, 1.0);
  std::vector<Complex> all(es.eigenvalues().begin(), es.eigenvalues().end());
  std::sort(all.begin(), all.end(),
            [&](Complex x, Complex y) { return std::abs(x - sigma) < std::abs(y - sigma); });
  NearestOptions no;
  no.count = 4;
  const EigenvaluesNear near = ClosedLoopPolesNear(loop, sigma, no);
  ASSERT_TRUE(near.converged) << near.message;
  for (std::size_t i = 0; i < near.values.size(); ++i) {
    EXPECT_LT(std::abs(near.values[i] - all[i]), 1e-8 * std::max(1.0, std::abs(all[i])));
  }
}

// Hess's pilot (built-in hess-row6) in series with a 10,000-state flexible vehicle: a chain of
// 5000 masses, total mass 1 kg, free ends (rigid body), velocity sensed at the far end, first
// flexible mode near 30 rad/s, 2 % damping there. CI runs it; the time is printed, not asserted.
TEST(SparseMargins, TenThousandStatePilotVehicleLoop) {
  const int n = 5000;
  const double m = 1.0 / n;
  const double w1 = 30.0;
  const double k = m * std::pow(w1 * n / kPi, 2.0);
  const double c = 2.0 * k * 0.02 / w1;
  const std::string spec = "mass-chain:" + std::to_string(n) + ",m=" + std::to_string(m) +
                           ",k=" + std::to_string(k) + ",c=" + std::to_string(c) +
                           ",ends=free,output=velocity,pilot=hess-row6";
  const auto t0 = std::chrono::steady_clock::now();
  const ModelSource model = LoadAnyModel(spec);
  ASSERT_TRUE(model.sparse);
  EXPECT_EQ(model.sparse->Plant().States(), 2 * n);
  BodeOptions bo;
  bo.points = 1000;
  bo.adaptive = false;
  const BodeData bode = Bode(model, bo);
  const auto t1 = std::chrono::steady_clock::now();
  const MarginReport r = Margins(model);
  const auto t2 = std::chrono::steady_clock::now();
  const double bode_s = std::chrono::duration<double>(t1 - t0).count();
  const double margins_s = std::chrono::duration<double>(t2 - t1).count();
  std::printf(
      "[timing] 10000-state pilot/vehicle loop: Bode (1000 points, range %.3g..%.3g "
      "rad/s) %.2f s; margins %.2f s (%d evaluations)\n",
      bode.range.lo_rad_s, bode.range.hi_rad_s, bode_s, margins_s, r.search_nodes);
  // Points where |L| underflows (far above the chain's modes, ~w^-(2n)) are left out.
  EXPECT_GT(bode.omega_rad_s.size(), 500u);
  EXPECT_LE(bode.omega_rad_s.size(), 1000u);
  ASSERT_FALSE(r.gain_crossovers.empty());
  // Below the first flexible mode the chain is a rigid body, y/f = 1/(M s) with M = 1 kg: the
  // loop there equals the pilot times 1/s, whose margins the transfer-function path gives.
  std::vector<std::string> unused;
  const TransferFunction rigid = PilotFactor("hess-row6", "test", &unused) * Tf({1.0}, {1.0, 0.0});
  const MarginReport ref = Margins(rigid);
  ASSERT_FALSE(ref.gain_crossovers.empty());
  EXPECT_NEAR(r.phase_margin_omega_rad_s, ref.phase_margin_omega_rad_s,
              0.05 * ref.phase_margin_omega_rad_s);
  ASSERT_TRUE(r.closed_loop_stable.has_value()) << r.nyquist.reason;
  ASSERT_TRUE(ref.closed_loop_stable.has_value());
  EXPECT_EQ(*r.closed_loop_stable, *ref.closed_loop_stable);
}

TEST(MatrixMarket, ParsesCoordinateArrayAndSymmetric) {
  const SparseMatrixD a = ParseMatrixMarket(
      "%%MatrixMarket matrix coordinate real general\n% comment\n2 3 2\n1 1 4.5\n2 3 -1e-3\n",
      "a.mtx");
  EXPECT_EQ(a.rows(), 2);
  EXPECT_EQ(a.cols(), 3);
  EXPECT_EQ(a.coeff(0, 0), 4.5);
  EXPECT_EQ(a.coeff(1, 2), -1e-3);
  const SparseMatrixD s = ParseMatrixMarket(
      "%%MatrixMarket matrix coordinate real symmetric\n2 2 2\n1 1 2\n2 1 -1\n", "s.mtx");
  EXPECT_EQ(s.coeff(0, 1), -1.0);
  EXPECT_EQ(s.coeff(1, 0), -1.0);
  const SparseMatrixD b =
      ParseMatrixMarket("%%MatrixMarket matrix array real general\n3 1\n1\n0\n2.5\n", "b.mtx");
  EXPECT_EQ(b.coeff(2, 0), 2.5);
  EXPECT_EQ(b.nonZeros(), 2);
}

void ExpectMarketError(const std::string& text, std::size_t line, const std::string& what,
                       long max_dimension = tol::kMatrixMarketMaxDimension) {
  try {
    (void)ParseMatrixMarket(text, "bad.mtx", max_dimension);
    ADD_FAILURE() << "no error for: " << text;
  } catch (const InputError& e) {
    EXPECT_EQ(e.where().input, "bad.mtx");
    ASSERT_TRUE(e.where().line.has_value()) << e.what();
    EXPECT_EQ(*e.where().line, line) << e.what();
    EXPECT_NE(std::string(e.what()).find(what), std::string::npos) << e.what();
  }
}

TEST(MatrixMarket, ErrorsNameFileAndLine) {
  ExpectMarketError("%%MatrixMarket matrix coordinate complex general\n1 1 1\n1 1 1 0\n", 1,
                    "complex");
  ExpectMarketError("not a banner\n", 1, "banner");
  ExpectMarketError("%%MatrixMarket matrix coordinate real general\n2 2\n", 2, "size line");
  ExpectMarketError("%%MatrixMarket matrix coordinate real general\n2 2 2\n1 1 1\n3 1 1\n", 4,
                    "row index");
  ExpectMarketError("%%MatrixMarket matrix coordinate real general\n2 2 1\n%\n1 2 x1\n", 4,
                    "number");
  ExpectMarketError("%%MatrixMarket matrix coordinate real general\n2 2 3\n1 1 1\n2 2 1\n", 5,
                    "expected 3 entries");
  ExpectMarketError("%%MatrixMarket matrix coordinate real general\n2 2 1\n1 1 1\n2 2 1\n", 4,
                    "more entries");
  ExpectMarketError("%%MatrixMarket matrix coordinate real general\n2 2 2\n1 1 1\n1 1 2\n", 4,
                    "duplicate");
  ExpectMarketError("%%MatrixMarket matrix coordinate real symmetric\n2 2 1\n1 2 1\n", 3,
                    "lower triangle");
  // The earliest line that repeats a position is named, whatever the positions' order.
  ExpectMarketError(
      "%%MatrixMarket matrix coordinate real general\n3 3 4\n3 3 1\n1 1 1\n1 1 2\n3 3 2\n", 5,
      "duplicate entry (1, 1)");
  ExpectMarketError("%%MatrixMarket matrix coordinate real symmetric\n3 3 3\n2 1 1\n3 3 1\n2 1 5\n",
                    5, "duplicate entry (2, 1)");
}

TEST(MatrixMarket, MaxDimensionIsTheCallersBound) {
  const std::string text = "%%MatrixMarket matrix coordinate real general\n11 2 0\n";
  EXPECT_EQ(ParseMatrixMarket(text, "a.mtx", 11).rows(), 11);
  ExpectMarketError(text, 2, "rows must be an integer from 0 to 10", 10);
  EXPECT_THROW((void)ParseMatrixMarket(text, "a.mtx", -1), std::invalid_argument);
  EXPECT_THROW((void)ParseMatrixMarket(text, "a.mtx", tol::kMatrixMarketMaxDimension + 1),
               std::invalid_argument);
}

// The input column of the largest model (1e8 states) is two ints of column index and its one
// entry: the matrix has no row-sized temporary (Eigen's setFromTriplets would allocate 400 MB).
TEST(MatrixMarket, TallestColumnCostsItsEntriesOnly) {
  const long n = tol::kMatrixMarketMaxDimension;
  const SparseMatrixD b =
      ParseMatrixMarket("%%MatrixMarket matrix coordinate real general\n" + std::to_string(n) +
                            " 1 2\n" + std::to_string(n) + " 1 -2.5\n7 1 1e-300\n",
                        "b.mtx");
  EXPECT_EQ(b.rows(), n);
  EXPECT_EQ(b.cols(), 1);
  EXPECT_EQ(b.nonZeros(), 2);
  EXPECT_EQ(b.coeff(n - 1, 0), -2.5);
  EXPECT_EQ(b.coeff(6, 0), 1e-300);
}

// The direct column-major assembly against Eigen's own setFromTriplets, on a matrix with
// empty columns, explicit zeros, and the mirror halves of a skew-symmetric file.
TEST(MatrixMarket, AssemblyAgreesWithEigenTriplets) {
  const SparseMatrixD a = ParseMatrixMarket(
      "%%MatrixMarket matrix coordinate real skew-symmetric\n5 5 4\n5 1 3\n2 1 -1\n4 3 0\n"
      "5 4 7.25\n",
      "k.mtx");
  std::vector<Eigen::Triplet<double>> t = {{4, 0, 3.0}, {0, 4, -3.0}, {1, 0, -1.0}, {0, 1, 1.0},
                                           {3, 2, 0.0}, {2, 3, -0.0}, {4, 3, 7.25}, {3, 4, -7.25}};
  SparseMatrixD ref(5, 5);
  ref.setFromTriplets(t.begin(), t.end());
  ASSERT_EQ(a.nonZeros(), ref.nonZeros());
  ASSERT_TRUE(a.isCompressed());
  for (Eigen::Index j = 0; j <= a.cols(); ++j) {
    EXPECT_EQ(a.outerIndexPtr()[j], ref.outerIndexPtr()[j]) << "column " << j;
  }
  for (Eigen::Index k = 0; k < a.nonZeros(); ++k) {
    EXPECT_EQ(a.innerIndexPtr()[k], ref.innerIndexPtr()[k]) << "entry " << k;
    EXPECT_EQ(a.valuePtr()[k], ref.valuePtr()[k]) << "entry " << k;
  }
}

// A scenario file naming Matrix Market files of a 2-mass chain: same response as the generator.
TEST(MatrixMarket, ScenarioFileStateSpaceModel) {
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() / ("locus_mtx_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  MassChainOptions o;
  o.masses = 2;
  o.stiffness_n_m = 3.0;
  o.damping_n_s_m = 0.1;
  const SparseStateSpace chain = MassChain(o);
  auto write = [&](const std::string& name, const Eigen::MatrixXd& m) {
    std::ofstream f(dir / name);
    f << "%%MatrixMarket matrix coordinate real general\n";
    int nnz = 0;
    for (Eigen::Index i = 0; i < m.rows(); ++i)
      for (Eigen::Index j = 0; j < m.cols(); ++j) nnz += m(i, j) != 0.0;
    f << m.rows() << " " << m.cols() << " " << nnz << "\n";
    f.precision(17);
    for (Eigen::Index i = 0; i < m.rows(); ++i)
      for (Eigen::Index j = 0; j < m.cols(); ++j)
        if (m(i, j) != 0.0) f << i + 1 << " " << j + 1 << " " << m(i, j) << "\n";
  };
  write("A.mtx", Eigen::MatrixXd(chain.A()));
  write("E.mtx", Eigen::MatrixXd(chain.E()));
  write("B.mtx", chain.B());
  write("C.mtx", chain.C());
  {
    std::ofstream f(dir / "chain.toml");
    f << "[model]\nstate_space = { a = \"A.mtx\", b = \"B.mtx\", c = \"C.mtx\", e = \"E.mtx\", "
         "open_loop_rhp_poles = 0 }\nseries = \"2*(s+1)/(s+10)\"\n";
  }
  const ModelSource model = LoadAnyModel((dir / "chain.toml").string());
  ASSERT_TRUE(model.sparse);
  const TransferFunction factor = Tf({2, 2}, {1, 10});
  const SparseFrequencyEvaluator ev(chain);
  for (double w : {0.1, 1.0, 2.0, 10.0}) {
    const Complex got = model.sparse->Evaluate({w})[0];
    const Complex want = factor.FrequencyResponse(w) * ev.Response(w);
    EXPECT_LT(std::abs(got - want), 1e-12 * std::abs(want));
  }
  EXPECT_THROW(LoadModel((dir / "chain.toml").string()), InputError);
  // A bad entry in B.mtx: InputError naming B.mtx and the line.
  {
    std::ofstream f(dir / "B.mtx");
    f << "%%MatrixMarket matrix coordinate real general\n4 1 1\n5 1 1.0\n";
  }
  try {
    (void)LoadAnyModel((dir / "chain.toml").string());
    ADD_FAILURE() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(e.where().input.find("B.mtx"), std::string::npos) << e.what();
    EXPECT_EQ(e.where().line.value_or(0), 3u) << e.what();
  }
  std::filesystem::remove_all(dir);
}

TEST(MassChainSpec, BadKeysAreInputErrors) {
  EXPECT_THROW(LoadAnyModel("mass-chain:"), InputError);
  EXPECT_THROW(LoadAnyModel("mass-chain:10,q=1"), InputError);
  EXPECT_THROW(LoadAnyModel("mass-chain:10,ends=hinged"), InputError);
  EXPECT_THROW(LoadAnyModel("mass-chain:10,k=-1"), InputError);
  EXPECT_THROW(LoadAnyModel("mass-chain:10,pilot=nobody"), InputError);
}

}  // namespace
}  // namespace locus
