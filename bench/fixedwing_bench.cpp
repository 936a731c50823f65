// Fixed-wing airplane (Whirlwind R-64) step cost: one RK4 step with every coefficient table, the
// engines, the stall and ground logic and the hinge moments, for both data sets.
#include <benchmark/benchmark.h>

#include <string>

#include "avfed/fedkit/scenario.hpp"
#include "avfed/model_config/fixedwing_config.hpp"
#include "avfed/models/fixedwing/airplane.hpp"

namespace fw = avfed::models::fixedwing;

namespace {
const std::string kData = std::string(AVFED_BENCH_SOURCE_DIR) + "/models/fixedwing/data/";

void StepAt(benchmark::State& state, const char* file, double speed, double rate_hz) {
  const fw::AirplaneModel m(avfed::model_config::LoadAirplaneFile(kData + file));
  const fw::TrimResult t = m.Trim({.airspeed_mps = speed, .altitude_m = 1000, .bank_rad = 0.3});
  fw::State s = t.state;
  fw::Inputs in = t.inputs;
  std::int64_t k = 0;
  for (auto _ : state) {
    if (k % 3200 == 0) s = t.state;  // stay near the trimmed turn
    in.elevator = t.inputs.elevator + 1e-3 * static_cast<double>(k % 64);
    benchmark::DoNotOptimize(m.Step(in, 1.0 / rate_hz, s));
    ++k;
  }
}
}  // namespace

static void BM_FixedwingStepLightSingle32Hz(benchmark::State& state) { StepAt(state, "c172_class.toml", 50, 32); }
BENCHMARK(BM_FixedwingStepLightSingle32Hz);

static void BM_FixedwingStepTwin32Hz(benchmark::State& state) { StepAt(state, "dc3_class.toml", 70, 32); }
BENCHMARK(BM_FixedwingStepTwin32Hz);

static void BM_FixedwingTrimTwin(benchmark::State& state) {
  const fw::AirplaneModel m(avfed::model_config::LoadAirplaneFile(kData + "dc3_class.toml"));
  for (auto _ : state) benchmark::DoNotOptimize(m.Trim({.airspeed_mps = 70, .altitude_m = 1000}));
}
BENCHMARK(BM_FixedwingTrimTwin)->Unit(benchmark::kMillisecond);

BENCHMARK_MAIN();
