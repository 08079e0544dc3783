// Iterative refinement of the sparse frequency response (sparse_refine.hpp): on a stiff free
// chain whose pencil jwE - A is ill-conditioned at low frequency, the unrefined LU loses digits
// (both paths) and the refined response is within tol::kSparseRefineTolerance of the chain's
// closed form; the value still depends on w only; non-convergence is reported.
//
// The chain: the README's stiff free chain (m = 0.0002 kg, k = 455945.4 N/m, c = 607.9 N s/m,
// velocity output) with 200 masses instead of 5000 (400 states): the same k/m, so the same
// ill-conditioning at low frequency (measured, unrefined, against the recurrence closed form:
// 2.5e-4 at 0.01 rad/s, 2.8e-7 at 0.1, 3.6e-7 at 0.356; the 5000-mass chain: 2.5e-4, 7.4e-8,
// 9.5e-7). The closed forms: tests/support/mass_chain_modal.hpp.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <complex>
#include <string>
#include <vector>

#include "locus/core/error.hpp"
#include "locus/frequency/frequency.hpp"
#include "locus/frequency/margins.hpp"
#include "locus/sparse/sparse_loop.hpp"
#include "locus/sparse/sparse_state_space.hpp"
#include "mass_chain_modal.hpp"

namespace locus {
namespace {

using testing::MassChainModalResponse;
using testing::MassChainRecurrenceResponse;

double RelErr(Complex a, Complex b) {
  return std::abs(a - b) / std::abs(b);
}

MassChainOptions StiffChain() {
  MassChainOptions o = testing::ReadmeChain();
  o.masses = 200;
  return o;
}

SparseResponseOptions Method(bool refactor, bool refine, int threads = 1) {
  SparseResponseOptions o;
  o.threads = threads;
  o.refactor = refactor;
  o.refine = refine;
  return o;
}

std::vector<double> LogGrid(double lo, double hi, int count) {
  std::vector<double> w;
  for (int i = 0; i < count; ++i) w.push_back(lo * std::pow(hi / lo, i / (count - 1.0)));
  return w;
}

// The two closed forms agree where the modal sum does not cancel (up to the first modes), on
// the stiff chain and on the benchmark's chain (fixed ends, mu = 1/6): the recurrence is the
// reference below, also above the band where the modal sum in long double has no digits left.
TEST(SparseRefine, RecurrenceClosedFormEqualsModalSum) {
  for (const MassChainOptions& o : {StiffChain(), testing::BenchChain(100)}) {
    for (double w : LogGrid(1e-3, o.free_ends ? 30.0 : 0.5, 25)) {
      EXPECT_LT(RelErr(MassChainRecurrenceResponse(o, w), MassChainModalResponse(o, w)), 1e-14)
          << "w = " << w << (o.free_ends ? " (stiff chain)" : " (bench chain)");
    }
  }
}

// Before: the LU alone (refine = false), on either path, is far from the closed form at low
// frequency. After: every frequency from 0.01 rad/s to 1e7 rad/s (the chain's default range is
// 0.3 rad/s to 9.6e6 rad/s) is within the tolerance, the estimates say so, and the accuracy
// report is clean.
TEST(SparseRefine, StiffFreeChainIsAccurateAtLowFrequency) {
  const MassChainOptions o = StiffChain();
  const SparseFrequencyEvaluator ev(MassChain(o));
  std::vector<double> w = {0.01, 0.1, 0.356};
  for (double x : LogGrid(0.01, 1e7, 46)) w.push_back(x);
  for (bool refactor : {true, false}) {
    SCOPED_TRACE(refactor ? "refactorized" : "fresh KLU factorization");
    const std::vector<Complex> before = ev.Responses(w, Method(refactor, false));
    SparseResponseAccuracy accuracy;
    const std::vector<Complex> after = ev.Responses(w, Method(refactor, true), &accuracy);
    // Measured before: 2.5e-4 at 0.01 rad/s on both paths.
    EXPECT_GT(RelErr(before[0], MassChainRecurrenceResponse(o, w[0])), 1e-5);
    EXPECT_TRUE(accuracy.Accurate()) << accuracy.message;
    EXPECT_EQ(accuracy.unconverged, 0);
    EXPECT_TRUE(accuracy.message.empty());
    EXPECT_LE(accuracy.worst_estimate, tol::kSparseRefineTolerance);
    for (std::size_t i = 0; i < w.size(); ++i) {
      SCOPED_TRACE("w = " + std::to_string(w[i]));
      const Complex exact = MassChainRecurrenceResponse(o, w[i]);
      EXPECT_LE(RelErr(after[i], exact), tol::kSparseRefineTolerance);
      EXPECT_LE(accuracy.estimate[i], tol::kSparseRefineTolerance);
      EXPECT_GE(accuracy.estimate[i], 0.0);
    }
  }
  const SparseFrequencyEvaluator::FactorCounts counts = ev.Counts();
  EXPECT_EQ(counts.refined, 2 * static_cast<long>(w.size()));
  EXPECT_GE(counts.refinement_steps, counts.refined);
  EXPECT_EQ(counts.unconverged, 0);
}

// The value at w still depends on w only, refinement included: Responses in any order and for
// any thread count equals Response(w) of a new evaluator bit for bit, and so do the estimates.
TEST(SparseRefine, RefinedValueDependsOnTheFrequencyOnly) {
  const SparseFrequencyEvaluator ev(MassChain(StiffChain()));
  const std::vector<double> w = LogGrid(0.01, 100.0, 23);
  SparseResponseAccuracy one_accuracy;
  const std::vector<Complex> one = ev.Responses(w, Method(true, true, 1), &one_accuracy);
  const std::vector<Complex> two = ev.Responses(w, Method(true, true, 2));
  const std::vector<double> reversed(w.rbegin(), w.rend());
  const std::vector<Complex> back = ev.Responses(reversed, Method(true, true, 3));
  for (std::size_t i = 0; i < w.size(); ++i) {
    SCOPED_TRACE("w = " + std::to_string(w[i]));
    const SparseFrequencyEvaluator fresh_evaluator(ev.Model());
    double estimate = 0.0;
    const Complex single = fresh_evaluator.Response(w[i], &estimate);
    EXPECT_EQ(one[i], single);
    EXPECT_EQ(two[i], single);
    EXPECT_EQ(back[w.size() - 1 - i], single);
    EXPECT_EQ(one_accuracy.estimate[i], estimate);
  }
}

// Far below the range, at 1e-4 rad/s, cond(jwE - A) u is above 1 (the unrefined LU is off by
// a factor of about 100): refinement cannot converge, and says so (per frequency, in the
// summary and in Counts()), on both paths; the frequencies that can be refined still are.
TEST(SparseRefine, ReportsNonConvergence) {
  const MassChainOptions o = StiffChain();
  for (bool refactor : {true, false}) {
    SCOPED_TRACE(refactor ? "refactorized" : "fresh KLU factorization");
    const SparseFrequencyEvaluator ev(MassChain(o));
    const std::vector<double> w = {1e-4, 0.01};
    SparseResponseAccuracy accuracy;
    const std::vector<Complex> g = ev.Responses(w, Method(refactor, true), &accuracy);
    EXPECT_FALSE(accuracy.Accurate());
    EXPECT_EQ(accuracy.unconverged, 1);
    EXPECT_GT(accuracy.estimate[0], 1e-3);
    EXPECT_EQ(accuracy.worst_omega_rad_s, 1e-4);
    EXPECT_NE(accuracy.message.find("did not reach 1e-10 at 1 of 2 frequencies"), std::string::npos)
        << accuracy.message;
    EXPECT_NE(accuracy.message.find("0.0001 rad/s"), std::string::npos) << accuracy.message;
    EXPECT_EQ(ev.Counts().unconverged, 1);
    EXPECT_LE(accuracy.estimate[1], tol::kSparseRefineTolerance);
    EXPECT_LE(RelErr(g[1], MassChainRecurrenceResponse(o, w[1])), tol::kSparseRefineTolerance);
  }
}

// Without refinement (refine = false) no estimate is made and nothing is counted as refined.
TEST(SparseRefine, UnrefinedHasNoEstimate) {
  const SparseFrequencyEvaluator ev(MassChain(StiffChain()));
  SparseResponseAccuracy accuracy;
  (void)ev.Responses({0.1, 1.0}, Method(true, false), &accuracy);
  ASSERT_EQ(accuracy.estimate.size(), 2u);
  EXPECT_TRUE(std::isnan(accuracy.estimate[0]));
  EXPECT_TRUE(std::isnan(accuracy.estimate[1]));
  EXPECT_TRUE(accuracy.Accurate());
  EXPECT_EQ(ev.Counts().refined, 0);
}

}  // namespace
}  // namespace locus

namespace locus {
namespace {

// The loop passes the refinement's verdict on to the analyses: a response-based Bode that
// reaches down to 1e-4 rad/s on the stiff chain says in a note that some values missed the
// tolerance (and where the worst is); over 0.01 .. 1000 rad/s nothing is said. Margins says
// it too when its search met such values (it goes far below and above the listed range for the
// Nyquist count's tails, where the stiff chain's pencil is beyond double precision): the note
// is the loop's AccuracyNote.
TEST(SparseRefine, LoopAnalysesNoteUnconvergedValues) {
  const SparseLoop below(MassChain(StiffChain()));
  BodeOptions o;
  o.omega_min_rad_s = 1e-4;
  o.omega_max_rad_s = 1e-2;
  o.points = 9;
  o.adaptive = false;
  const BodeData low = Bode(below, o);
  const auto said = std::find_if(low.notes.begin(), low.notes.end(), [](const std::string& n) {
    return n.find("iterative refinement did not reach 1e-10") != std::string::npos;
  });
  ASSERT_NE(said, low.notes.end()) << "no accuracy note";
  EXPECT_NE(said->find("at 0.0001 rad/s"), std::string::npos) << *said;
  EXPECT_EQ(below.AccuracyNote(), *said);

  const SparseLoop in_range(MassChain(StiffChain()));
  BodeOptions band;
  band.omega_min_rad_s = 1e-2;
  band.omega_max_rad_s = 1e3;
  const BodeData bode = Bode(in_range, band);
  EXPECT_TRUE(in_range.AccuracyNote().empty()) << in_range.AccuracyNote();
  for (const std::string& n : bode.notes) {
    EXPECT_EQ(n.find("iterative refinement"), std::string::npos) << n;
  }
  const SparseLoop searched(MassChain(StiffChain()));
  const MarginReport m = Margins(searched);
  const std::string note = searched.AccuracyNote();
  EXPECT_EQ(std::count(m.notes.begin(), m.notes.end(), note), note.empty() ? 0 : 1);
}

// The loop states each value's error (ResponseFunction::EvaluateWithError) as the evaluator
// estimates it: large at 1e-4 rad/s, where the refinement fails, within 1e-10 in the band; the
// values are those of Evaluate.
TEST(SparseRefine, LoopStatesEachValuesError) {
  const SparseLoop loop(MassChain(StiffChain()));
  const std::vector<double> w = {1e-4, 1.0, 100.0};
  std::vector<double> err;
  const std::vector<Complex> v = loop.EvaluateWithError(w, &err);
  ASSERT_EQ(err.size(), w.size());
  EXPECT_GT(err[0], 1e-10);
  EXPECT_LE(err[1], 1e-10);
  EXPECT_LE(err[2], 1e-10);
  double estimate = 0.0;
  const Complex g = loop.Evaluator().Response(w[0], &estimate);
  EXPECT_EQ(err[0], estimate);
  EXPECT_EQ(v[0], g);
  EXPECT_EQ(loop.Evaluate(w), v);
}

// L(s) off the axis (SparseLoop::EvaluateAt, the dominant-pole Newton of sparse sweeps), refined
// like the frequency response: at a complex s near the rigid-body poles, where the pencil is as
// ill-conditioned as at 0.01 rad/s, within 1e-10 of the chain's recurrence in long double; the
// derivative against a central difference of the recurrence; on the axis, the response.
TEST(SparseRefine, ValueAtComplexFrequency) {
  const MassChainOptions o = StiffChain();
  const SparseLoop loop(MassChain(o));
  for (const Complex s : {Complex(-0.02, 0.01), Complex(-0.5, 0.3), Complex(0.1, 40.0)}) {
    const SparseLoop::ValueAt v = loop.EvaluateAt(s);
    const Complex exact = testing::MassChainRecurrenceAt(o, s);
    EXPECT_TRUE(v.converged) << s;
    EXPECT_LE(v.relative_error, 1e-10) << s;
    EXPECT_LE(std::abs(v.value - exact), 1e-10 * std::abs(exact)) << s;
    const double h = 1e-4 * std::abs(s);
    const Complex slope =
        (testing::MassChainRecurrenceAt(o, s + h) - testing::MassChainRecurrenceAt(o, s - h)) /
        (2.0 * h);
    EXPECT_LE(std::abs(v.derivative - slope), 1e-6 * std::abs(slope))
        << s << " rel " << std::abs(v.derivative - slope) / std::abs(slope);
  }
  const double w = 0.37;
  const SparseLoop::ValueAt on_axis = loop.EvaluateAt(Complex(0.0, w));
  const Complex response = loop.Evaluate({w}).front();
  EXPECT_LE(std::abs(on_axis.value - response), 1e-10 * std::abs(response));
  EXPECT_THROW(loop.EvaluateAt(Complex(0.0, 0.0)), NumericalError);  // the rigid-body pole
}

}  // namespace
}  // namespace locus
