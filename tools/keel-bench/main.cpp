// keel-bench: Google Benchmark runner. Each tools/keel-bench/*_bench.cpp registers its cases;
// this file holds the baseline every ratio is taken against (measured in the same run,
// since timings on shared machines are noisy).
#include <benchmark/benchmark.h>

#include <cmath>

#include "app/cli.hpp"

namespace {

// Baseline: a trivial, fixed amount of floating-point work (one fused multiply-add chain
// of 16 steps). Ratios are "case time / baseline time" from the same process and run.
void BM_Baseline(benchmark::State& state) {
  double x = 1.0;
  for (auto _ : state) {
    for (int i = 0; i < 16; ++i) x = std::fma(x, 1.0000001, 1e-9);
    benchmark::DoNotOptimize(x);
  }
}
BENCHMARK(BM_Baseline);

}  // namespace

int main(int argc, char** argv) {
  if (const int rc = keel::app::simple_help_version(
          argc, argv, "keel-bench",
          "keel-bench [--benchmark_filter=REGEX] [--benchmark_format=json] ... (Google Benchmark options: "
          "--benchmark_list_tests, --benchmark_repetitions=N)\n  Keel's benchmarks, each reported with the "
          "baseline BM_Baseline of the same run (make bench turns them into ratios).");
      rc >= 0) {
    return rc;
  }
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 2;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
