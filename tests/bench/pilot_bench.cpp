// Cost of the structural-model loops, each against a baseline in the same run:
//  * DelaySum::FrequencyResponse of the row-6 outer loop (one term) and of the row-1 loop (two
//    delays) against TransferFunction::FrequencyResponse of the same row-6 loop;
//  * building the row-6 loop from its scenario (LoadModel("hess-row6")) against forming the
//    same TransferFunction from its hand-derived coefficients.
#include <benchmark/benchmark.h>

#include "locus/pilot/scenarios.hpp"
#include "locus/scenario/model_source.hpp"

namespace {

using locus::Complex;

void BM_Row6TransferFunctionResponse(benchmark::State& state) {
  const locus::TransferFunction l =
      locus::pilot::HessTable1Model(6).OuterLoopExact(locus::pilot::Fig7EffectiveVehicle(1.0));
  double w = 0.8;
  for (auto _ : state) {
    benchmark::DoNotOptimize(l.FrequencyResponse(w));
    w = w < 10.0 ? w * 1.0001 : 0.8;
  }
}
BENCHMARK(BM_Row6TransferFunctionResponse);

void BM_Row6DelaySumResponse(benchmark::State& state) {
  const locus::DelaySum l =
      locus::pilot::HessTable1Model(6).OuterLoop(locus::pilot::Fig7EffectiveVehicle(1.0));
  double w = 0.8;
  for (auto _ : state) {
    benchmark::DoNotOptimize(l.FrequencyResponse(w));
    w = w < 10.0 ? w * 1.0001 : 0.8;
  }
}
BENCHMARK(BM_Row6DelaySumResponse);

void BM_Row1TwoDelayResponse(benchmark::State& state) {
  const locus::DelaySum l =
      locus::pilot::HessTable1Model(1).OuterLoop(locus::pilot::PowerLawVehicle(0, 1.0));
  double w = 0.8;
  for (auto _ : state) {
    benchmark::DoNotOptimize(l.FrequencyResponse(w));
    w = w < 10.0 ? w * 1.0001 : 0.8;
  }
}
BENCHMARK(BM_Row1TwoDelayResponse);

void BM_Row6ByHandCoefficients(benchmark::State& state) {
  for (auto _ : state) {
    // 0.77 * 100 (s + 5) exp(-0.5 s) / (s^4 + 19.14 s^3 + 1170.7 s^2 + 500 s)
    locus::TransferFunction l(locus::Polynomial::FromAscending({385.0, 77.0}),
                              locus::Polynomial::FromAscending({0.0, 500.0, 1170.7, 19.14, 1.0}),
                              0.5);
    benchmark::DoNotOptimize(l);
  }
}
BENCHMARK(BM_Row6ByHandCoefficients);

void BM_Row6LoadModel(benchmark::State& state) {
  for (auto _ : state) benchmark::DoNotOptimize(locus::LoadModel("hess-row6"));
}
BENCHMARK(BM_Row6LoadModel);

}  // namespace

BENCHMARK_MAIN();
