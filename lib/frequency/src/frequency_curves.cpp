#include "locus/frequency/frequency_curves.hpp"

namespace locus {

NyquistData NyquistCurve(const TransferFunction& loop, const BodeOptions& options) {
  const BodeData bode = Bode(loop, options);
  const FrequencyEvaluator evaluator(loop);
  NyquistData out;
  out.omega_rad_s = bode.omega_rad_s;
  out.real.reserve(bode.omega_rad_s.size());
  out.imag.reserve(bode.omega_rad_s.size());
  for (double w : bode.omega_rad_s) {
    const Complex l = evaluator.Response(w);
    out.real.push_back(l.real());
    out.imag.push_back(l.imag());
  }
  out.range = bode.range;
  out.base_points = bode.base_points;
  out.added_points = bode.added_points;
  out.notes = bode.notes;
  return out;
}

BodeData NicholsCurve(const TransferFunction& loop, const BodeOptions& options) {
  return Bode(loop, options);
}

NyquistData NyquistCurve(const ResponseFunction& loop, const BodeOptions& options) {
  const BodeData bode = Bode(loop, options);
  const std::vector<Complex> l = loop.Evaluate(bode.omega_rad_s);
  NyquistData out;
  out.omega_rad_s = bode.omega_rad_s;
  for (const Complex& z : l) {
    out.real.push_back(z.real());
    out.imag.push_back(z.imag());
  }
  out.range = bode.range;
  out.base_points = bode.base_points;
  out.added_points = bode.added_points;
  out.notes = bode.notes;
  return out;
}

BodeData NicholsCurve(const ResponseFunction& loop, const BodeOptions& options) {
  return Bode(loop, options);
}

}  // namespace locus
