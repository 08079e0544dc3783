// RunRefine with fused multiply-subtract products (sparse_refine_lanes.hpp): this file is
// compiled with -mavx2 -mfma -ffp-contract=off on x86-64 (lib/sparse/CMakeLists.txt) and called
// only where the processor has AVX2 and FMA (PivotedLu::Refine checks).
#include "sparse_refine_lanes.hpp"

// As in sparse_refine.cpp: the vector helpers are always inlined, no vector crosses a call.
#pragma GCC diagnostic ignored "-Wpsabi"

namespace locus::detail {

#if LOCUS_REFINE_FMA
void RunRefineFma(const lanes::RefinePattern& s, const double* w, const bool* want, double* g_re,
                  double* g_im, RefineOutcome* out) {
  RefineLanes(s, w, want, g_re, g_im, out);
}
bool RefineFmaCompiled() {
  return true;
}
#else
void RunRefineFma(const lanes::RefinePattern&, const double*, const bool*, double*, double*,
                  RefineOutcome*) {}
bool RefineFmaCompiled() {
  return false;
}
#endif

}  // namespace locus::detail
