#include <cmath>

#include "locus/core/error.hpp"
#include "locus/core/format.hpp"
#include "locus/pilot/structural_model.hpp"

namespace locus::pilot {
namespace {

[[noreturn]] void Refuse(const std::string& input_name, const std::string& key, double value,
                         const std::string& message) {
  throw InputError({.input = input_name, .key = key, .text = locus::Format(value)}, message);
}

void RequireNonNegative(const std::string& input_name, const std::string& key, double value,
                        const std::string& what) {
  if (!(std::isfinite(value) && value >= 0.0)) {
    Refuse(input_name, key, value, key + " (" + what + ") must be finite and >= 0");
  }
}

void RequirePositive(const std::string& input_name, const std::string& key, double value,
                     const std::string& what) {
  if (!(std::isfinite(value) && value > 0.0)) {
    Refuse(input_name, key, value, key + " (" + what + ") must be finite and > 0");
  }
}

TransferFunction Constant(double c) {
  return TransferFunction::Gain(c);
}

}  // namespace

void StructuralModel::ValidateInnerLoop(const std::string& input_name) const {
  if (k < 0 || k > 2) {
    throw InputError({.input = input_name, .key = "k", .text = std::to_string(k)},
                     "k (order of the controlled element near crossover, Eq. 1) must be 0, 1 "
                     "or 2");
  }
  RequireNonNegative(input_name, "K1", K1, "spindle/tendon-organ gain of Y_f");
  RequireNonNegative(input_name, "K2", K2, "internal-model gain of Y_m");
  RequirePositive(input_name, "T1", T1, "washout time constant of Y_f, s");
  if (k != 1) {
    RequirePositive(input_name, "T2", T2,
                    "internal-model time constant, s, used by Y_m when k = " + std::to_string(k));
  }
  RequireNonNegative(input_name, "zeta_n", zeta_n, "neuromuscular damping ratio");
  RequirePositive(input_name, "omega_n", omega_n, "neuromuscular natural frequency, rad/s");
}

void StructuralModel::Validate(const std::string& input_name) const {
  ValidateInnerLoop(input_name);
  if (!(P1 >= 0.0 && P1 <= 1.0)) {
    Refuse(input_name, "P1", P1, "P1 (probability of error-rate control) must be in [0, 1]");
  }
  if (P1 < 1.0) RequireNonNegative(input_name, "K_e", K_e, "visual gain on e_d, used when P1 < 1");
  if (P1 > 0.0) {
    RequireNonNegative(input_name, "K_edot", K_edot, "visual gain on de_d/dt, used when P1 > 0");
    RequireNonNegative(input_name, "tau1", tau1, "error-rate delay, s, used when P1 > 0");
  }
  RequireNonNegative(input_name, "tau0", tau0, "central delay, s");
  if (display.Num().IsZero()) {
    throw InputError({.input = input_name, .key = "display", .text = display.ToString()},
                     "the display Y_de is identically zero");
  }
}

TransferFunction StructuralModel::Neuromuscular() const {
  ValidateInnerLoop();
  const double w2 = omega_n * omega_n;
  return TransferFunction(Polynomial::Constant(w2),
                          Polynomial::FromAscending({w2, 2.0 * zeta_n * omega_n, 1.0}));
}

TransferFunction StructuralModel::SpindleFeedback() const {
  ValidateInnerLoop();
  return TransferFunction(Polynomial::FromAscending({0.0, K1}),
                          Polynomial::FromAscending({1.0 / T1, 1.0}));
}

TransferFunction StructuralModel::InternalModel() const {
  ValidateInnerLoop();
  switch (k) {
    case 0:
      return TransferFunction(Polynomial::FromAscending({K2 / T2, K2}), Polynomial::Constant(1.0));
    case 1:
      return Constant(K2);
    default:
      return TransferFunction(Polynomial::Constant(K2), Polynomial::FromAscending({1.0 / T2, 1.0}));
  }
}

TransferFunction StructuralModel::ProprioceptiveFeedback() const {
  return Series(SpindleFeedback(), InternalModel());
}

DelaySum StructuralModel::VisualPath() const {
  Validate();
  std::vector<DelayedNumerator> terms;
  if (P1 < 1.0) terms.push_back({Polynomial::Constant((1.0 - P1) * K_e), 0.0});
  if (P1 > 0.0) terms.push_back({Polynomial::FromAscending({0.0, P1 * K_edot}), tau1});
  return DelaySum(std::move(terms), Polynomial::Constant(1.0));
}

TransferFunction StructuralModel::CentralDelay() const {
  RequireNonNegative("structural model", "tau0", tau0, "central delay, s");
  return TransferFunction(Polynomial::Constant(1.0), Polynomial::Constant(1.0), tau0);
}

TransferFunction StructuralModel::InnerClosedLoop() const {
  return Feedback(Neuromuscular(), ProprioceptiveFeedback());
}

TransferFunction StructuralModel::InnerLoopGainFunction() const {
  StructuralModel unit = *this;
  unit.K2 = 1.0;
  return Series(unit.Neuromuscular(), unit.ProprioceptiveFeedback());
}

Polynomial StructuralModel::InnerCharacteristicPolynomial(double K2_value) const {
  if (!std::isfinite(K2_value)) {
    Refuse("inner-loop gain", "K2", K2_value, "the inner-loop gain K2 must be finite");
  }
  const TransferFunction g = InnerLoopGainFunction();
  return g.Den() + K2_value * g.Num();
}

DelaySum StructuralModel::PilotDescribingFunction() const {
  return VisualPath() * CentralDelay() * InnerClosedLoop();
}

DelaySum StructuralModel::OuterLoop(const TransferFunction& vehicle,
                                    int* cancelled_powers_of_s) const {
  return (PilotDescribingFunction() * display * vehicle)
      .CancelCommonPowersOfS(cancelled_powers_of_s);
}

DelaySum StructuralModel::OuterLoopPerUnitGain(const TransferFunction& vehicle) const {
  Validate();
  StructuralModel unit = *this;
  if (P1 == 0.0) {
    unit.K_e = 1.0;
  } else if (P1 == 1.0) {
    unit.K_edot = 1.0;
  }
  return unit.OuterLoop(vehicle);
}

bool StructuralModel::OuterLoopHasSingleDelay() const {
  return VisualPath().HasSingleDelay();
}

TransferFunction StructuralModel::OuterLoopExact(const TransferFunction& vehicle) const {
  if (!OuterLoopHasSingleDelay()) {
    throw InputError({.input = "structural model", .key = "P1", .text = locus::Format(P1)},
                     "with 0 < P1 < 1 and tau1 = " + locus::Format(tau1) +
                         " s > 0 the loop holds two delays (tau0 and tau0 + tau1) in parallel; "
                         "it is not a rational function times one delay: evaluate the DelaySum "
                         "(OuterLoop) or use a Pade form (OuterLoopPade)");
  }
  return OuterLoop(vehicle).ToTransferFunction();
}

TransferFunction StructuralModel::OuterLoopPade(const TransferFunction& vehicle, int order) const {
  return OuterLoop(vehicle).ToPade(order);
}

std::string StructuralModel::OuterGainName() const {
  Validate();
  if (P1 == 0.0) return "K_e";
  if (P1 == 1.0) return "K_edot";
  return "visual_gain_scale";
}

double StructuralModel::OuterGain() const {
  Validate();
  if (P1 == 0.0) return K_e;
  if (P1 == 1.0) return K_edot;
  return 1.0;
}

}  // namespace locus::pilot
