// Design studies: parameter sweeps over a full grid, and inverse questions ("which value of a
// parameter meets a target?"), on every core and beyond one machine (shards).
//
// Target. A MODEL as LoadModel takes it (model_source.hpp): a built-in scenario, a scenario file
// (.toml) or an expression; the swept and solved names are its parameters (for an expression,
// the identifiers it uses). At each point the model is built again with the point's values as
// overrides (Scenario::Build, BuiltinScenario::Build), so every point is exactly the single-point
// analysis of `locus margins MODEL` with those overrides.
//
// Sparse targets. A MODEL that LoadAnyModel (sparse_model.hpp) reads as a sparse state-space
// model: "mass-chain:N[,key=value...]" or a scenario file whose [model] is state_space or
// mass_chain. Its parameters are those of SparseModelParameters: the chain keys n (masses,
// an integer), m, k, c, mu, gain, which replace the spec's values; with pilot = NAME the
// structural-model parameters of that built-in scenario (K_e, K2, T1, tau0, ...; Y_de Y_p is
// rebuilt with them, the chain replacing the scenario's vehicle; the pilot's order k gives way
// to the chain's stiffness k); a scenario file's [parameters], used by its series = "...". Each
// point is the single-point `locus margins MODEL --param NAME=VALUE ...`. The delay is always
// exact (--delay pade:N is refused). Measures:
//   margins and closed_loop_stable: Margins(const ResponseFunction&) (refined grid, Nyquist
//     with P from the model, see response_function.hpp);
//   dominant_pole, dominant_damping: up to tol::kSparseDenseEigenMaxStates closed-loop states
//     the rightmost of all the closed-loop poles (dense eigenvalues of SparseLoop::ClosedLoop,
//     the delay by its Pade approximant); above, the rightmost of the
//     tol::kStudySparseDominantCount closed-loop poles nearest j w_c (ClosedLoopPolesNear, w_c
//     the headline gain crossover): the dominant poles near the crossover, not a proof that no
//     pole lies further right; a row error when there is no gain crossover or when the Nyquist
//     count says unstable and none of them is in the right half-plane. With a delay, each is
//     refined by Newton on 1 + L(s) = 0 with the exact delay (L(s) by a sparse complex LU at s;
//     tol::kQuasiPolynomialNewtonStepRel, kQuasiPolynomialResidual on |1 + L| / (1 + |L|),
//     kStudyPadePoleMatch);
//   jw_crossing: the lowest phase crossover (arg L = -180 deg mod 360) with w > 0 of the
//     margins search, jw_crossing_gain = 1 / |L| there (the root-locus gain multiplying L);
//     a row error when the search found none in its range (no proof that none lies above) or
//     when the phase was not tracked (|L| <= tol::kResponseTrackMagnitude) below the crossing
//     found, where a lower crossing is not excluded;
//   inner_real_root: not available (not a pilot scenario).
//
// Grid. Each axis is NAME=START:STOP:COUNT[:log]: COUNT >= 1 values from START to STOP (both
// included; COUNT = 1 is START alone), equally spaced, or geometrically spaced with ":log"
// (START, STOP > 0): v_i = START + (STOP - START) i/(COUNT-1), v_i = START
// (STOP/START)^(i/(COUNT-1)), the last value set to STOP exactly. START > STOP runs downward. The
// grid is the Cartesian product, the first axis varying slowest; point p has the row-major index p.
//
// Measures (ListMeasures; the column names carry the units):
//   gain_margin, gain_margin_db, gain_margin ... phase_crossover_rad_s: MarginReport's headline
//     values (margins.hpp, exact delay or Pade(N) as MeasureOptions says); +inf when there is no
//     crossover of that kind;
//   closed_loop_stable: MarginReport::closed_loop_stable (Nyquist; empty when undecided);
//   dominant_pole (columns dominant_pole_re_1_s, dominant_pole_im_rad_s), dominant_damping: the
//     rightmost closed-loop pole of 1 + L (the one with Im >= 0 of a pair), zeta = -Re s/|s|.
//     Rational loop: the roots of D + N. With a delay: the rightmost root of the Pade-substituted
//     closed loop of Margins' second opinion, refined by Newton on the exact quasi-polynomial
//     D(s) + N(s) e^(-sT) (tol::kQuasiPolynomialNewtonStepRel, kQuasiPolynomialResidual,
//     kStudyPadePoleMatch);
//   jw_crossing (jw_crossing_rad_s, jw_crossing_gain): the lowest crossing with omega > 0 of the
//     root locus 1 + K G = 0, G = L / nominal gain, and the value K of the model's gain variable
//     there (ModelSource::gain_name; an expression's gain is a factor multiplying L): JwCrossings
//     of root_locus.hpp (exact phase condition with a delay); empty when the locus never crosses;
//   inner_real_root (inner_real_root_1_s), pilot scenarios only: the rightmost real root of the
//     inner characteristic polynomial Den(G_inner) + K2 Num(G_inner) at the model's K2 (Fig. 11:
//     the root that migrates from -5 toward the origin, -0.430 for row 6).
//
// Failures. A point whose model cannot be built or whose analysis throws (InputError,
// NumericalError) is a row whose `error` says why; its measure cells are empty. Names that are
// not parameters, bad axes or measures throw InputError before any point is evaluated.
//
// Parallel evaluation. RunSweep evaluates the points with `jobs` std::threads taking indices from
// a shared atomic counter; each result goes to its own slot, so the output is identical
// whatever `jobs` is (every point is computed the same way by whichever thread takes it).
//
// Shards. Shard I of N (1 <= I <= N) holds the points [floor((I-1) P / N), floor(I P / N)) of
// the P grid points. io::MergeSweepOutputs (locus/io/study_io.hpp) joins the outputs of all N
// shards (CSV or JSON, any order) into the bytes the unsharded run writes.
//
// Solve. The value x of one parameter (others fixed) with measure(x) = target, by Brent's method
// (locus/core/detail/brent.hpp) on f(x) = measure(x) - target over a bracket with a sign change:
// stops when the bracket is below 2 eps |x| + tol::kStudySolveRelTol max(|LO|, |HI|). Throws
// InputError (exit 2) when the bracket does not bracket (same sign or undefined at an end),
// NumericalError (exit 1) when Brent does not converge in max_evaluations, when the measure is
// undefined inside the bracket, or when the point found is a jump of the measure (|f| >
// tol::kStudySolveResidual max(1, |target|)).
#pragma once

#include <cstddef>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "locus/frequency/tolerances.hpp"
#include "locus/model/expression.hpp"
#include "locus/scenario/model_source.hpp"
#include "locus/sparse/tolerances.hpp"
#include "locus/study/tolerances.hpp"

namespace locus::study {

// --- Grid ------------------------------------------------------------------------------------

struct ParameterAxis {
  std::string name;
  double start = 0.0;
  double stop = 0.0;
  int count = 1;
  bool log = false;
  std::string spec;  ///< as given, for messages and outputs
  /// The count values (see the file comment).
  std::vector<double> Values() const;
};

/// Parses NAME=START:STOP:COUNT[:log]. Throws InputError ({input_name, position, text}) for a
/// missing part, a non-number, COUNT outside 1..1e8, a non-finite end, or :log with an end <= 0.
ParameterAxis ParseParameterAxis(const std::string& spec,
                                 const std::string& input_name = "--param");

struct Grid {
  std::vector<ParameterAxis> axes;
  std::vector<std::vector<double>> values;  ///< values[a] = axes[a].Values()
  std::size_t Size() const;                 ///< product of the counts
  /// The values at row-major index `index` (< Size()), one per axis.
  std::vector<double> Point(std::size_t index) const;
};

/// The grid of `axes` (at least one; distinct names; at most tol::kStudyMaxGridPoints points).
/// Throws InputError.
Grid MakeGrid(std::vector<ParameterAxis> axes);

/// [first, end) of shard `index` of `count` (1-based) over `total` points.
std::pair<std::size_t, std::size_t> ShardRange(std::size_t total, int index, int count);
/// Parses "I/N", 1 <= I <= N <= 1e6. Throws InputError naming `input_name`.
std::pair<int, int> ParseShard(const std::string& text, const std::string& input_name = "--shard");

// --- Measures --------------------------------------------------------------------------------

struct MeasureInfo {
  std::string name;                  ///< "dominant_pole"
  std::vector<std::string> columns;  ///< "dominant_pole_re_1_s", "dominant_pole_im_rad_s"
  std::string description;
  bool pilot_only = false;  ///< needs a structural-model scenario
  bool boolean = false;     ///< true/false (closed_loop_stable)
};

/// Every measure, in the order of the file comment.
const std::vector<MeasureInfo>& ListMeasures();
/// "a,b,c" (names or column names; "all": every measure the target has). Duplicates are
/// dropped; the result keeps the listed order. Throws InputError naming the unknown measure
/// and listing the known ones, or a pilot-only measure for a target that is not a pilot model.
std::vector<std::string> ParseMeasureList(const std::string& list, bool pilot_target,
                                          const std::string& input_name = "--measure");
/// The default measures: every measure the target has.
std::vector<std::string> DefaultMeasures(bool pilot_target);
/// The output columns of `measures`, in order.
std::vector<std::string> MeasureColumns(const std::vector<std::string>& measures);
/// Whether `column` is a boolean column.
bool IsBooleanColumn(const std::string& column);

struct MeasureOptions {
  /// 0: exact delay (default); N >= 1: the loop's delay replaced by its [N/N] Pade approximant.
  int pade_order = 0;
  bool IsValid(std::string* why) const;
};

// --- Target ----------------------------------------------------------------------------------

/// A model that can be rebuilt at parameter values (see the file comment).
class StudyTarget {
 public:
  /// Resolves `spec` like LoadModel; a scenario file is parsed once here. Throws InputError.
  static StudyTarget Load(const std::string& spec, const std::string& input_name = "MODEL");

  const std::string& Spec() const;
  /// A structural-model (pilot) scenario: built-in, or a scenario file with builtin = "...".
  bool IsPilot() const;
  /// A sparse state-space model (see "Sparse targets" in the file comment).
  bool IsSparse() const;
  /// Throws InputError unless every name of `probe` is a parameter of the target. For an
  /// expression: the expression must build with the probe values, and each name must be used
  /// (leaving it out makes the expression fail to build).
  void CheckParameters(const Parameters& probe) const;
  /// The nominal value of a parameter (scenario default), if it has one.
  std::optional<double> NominalValue(const std::string& name) const;
  /// The output column of a parameter: its name, with "_s" or "_rad_s" appended when a built-in
  /// scenario documents that unit for it ("T1" -> "T1_s").
  std::string ParameterColumn(const std::string& name) const;
  /// The loop with `values` applied (throws like LoadModel).
  ModelSource Build(const Parameters& values) const;
  /// The inner loop's characteristic polynomial Den(G_inner) + K2 Num(G_inner) at the values
  /// (pilot targets only; throws InputError otherwise, or for invalid values).
  Polynomial InnerCharacteristicPolynomial(const Parameters& values) const;

 private:
  struct Impl;
  std::shared_ptr<const Impl> impl_;
};

// --- Points and sweeps -----------------------------------------------------------------------

/// One grid point: its index, parameter values, one value per measure column (NaN: empty; for a
/// boolean column 1 or 0), and the error (empty when every measure was computed).
struct PointResult {
  std::size_t point = 0;
  std::vector<double> parameters;
  std::vector<double> values;
  std::string error;
};

/// The measures at `values` (overrides of the target's parameters). Never throws for a failing
/// analysis: the error is in the result.
PointResult EvaluatePoint(const StudyTarget& target, const std::vector<std::string>& measures,
                          const Parameters& values, const MeasureOptions& options = {});

struct SweepOptions {
  int jobs = 0;  ///< threads; <= 0: std::thread::hardware_concurrency()
  int shard_index = 1;
  int shard_count = 1;
  MeasureOptions measure;
  /// Values applied at every point besides the swept ones (not swept; a name may not be both).
  Parameters fixed;
  /// Called on the calling thread about every 100 ms and once at the end with (done, total) of
  /// this shard's points; may be empty.
  std::function<void(std::size_t, std::size_t)> progress;
  bool IsValid(std::string* why) const;
};

struct SweepResult {
  std::string scenario;  ///< the MODEL as given
  std::string delay_model = "exact";
  Parameters fixed;  ///< SweepOptions::fixed
  Grid grid;
  std::vector<std::string> measures;
  std::vector<std::string> parameter_columns;
  std::vector<std::string> measure_columns;
  int shard_index = 1;
  int shard_count = 1;
  std::size_t first_point = 0;  ///< [first_point, end_point) of the grid
  std::size_t end_point = 0;
  std::vector<PointResult> rows;  ///< ascending point index
};

/// Evaluates the shard's points of `grid`. Throws InputError for invalid options, names that
/// are not parameters of the target, or invalid measures.
SweepResult RunSweep(const StudyTarget& target, const Grid& grid,
                     const std::vector<std::string>& measures, const SweepOptions& options = {});

// The sweep's outputs (CSV, JSON) and the merge of shard outputs are written by io:
// locus/io/study_io.hpp (io::SweepToCsv, io::SweepToJson, io::MergeSweepOutputs).

// --- Solve -----------------------------------------------------------------------------------

struct SolveOptions {
  /// <= 0: tol::kStudySolveRelTol (relative to max(|LO|, |HI|)).
  double relative_tolerance = 0.0;
  /// <= 0: tol::kStudySolveMaxEvaluations.
  int max_evaluations = 0;
  /// <= 0: tol::kStudySolveResidual (relative to max(1, |target|)).
  double residual_tolerance = 0.0;
  MeasureOptions measure;
  bool IsValid(std::string* why) const;
};

struct SolveResult {
  std::string parameter;
  std::string measure;  ///< the column
  double target = 0.0;
  double value = 0.0;          ///< the parameter value found
  double measure_value = 0.0;  ///< the measure there
  double residual = 0.0;       ///< measure_value - target
  double bracket_lo = 0.0, bracket_hi = 0.0;
  double residual_lo = 0.0, residual_hi = 0.0;  ///< f at the bracket ends
  bool bracket_automatic = false;
  double tolerance = 0.0;                ///< the x tolerance (absolute, the parameter's unit)
  double residual_tolerance = 0.0;       ///< absolute, the measure's unit
  int evaluations = 0;                   ///< of the measure, bracket ends included
  int iterations = 0;                    ///< Brent's steps
  std::vector<std::string> assumptions;  ///< of the model at the solution
};

/// The value of `parameter` (others as in `fixed`) with measure column `measure` = target. No
/// bracket: searched around the parameter's nominal value (see tol::kStudySolveBracketDoublings;
/// InputError when there is none). Throws as the file comment says.
SolveResult Solve(const StudyTarget& target, const std::string& parameter,
                  const std::string& measure, double target_value,
                  std::optional<std::pair<double, double>> bracket, const Parameters& fixed = {},
                  const SolveOptions& options = {});

}  // namespace locus::study
