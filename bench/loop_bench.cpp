// Cost per call of the loop models (Google Benchmark): the Kalman estimator's prediction and its
// DME update, guidance, the control computer (scheduled gains + trim lookup), the cockpit.
#include <benchmark/benchmark.h>

#include <memory>
#include <numbers>
#include <string>

#include "avfed/model_config/helicopter_config.hpp"
#include "avfed/models/cockpit.hpp"
#include "avfed/models/control.hpp"
#include "avfed/models/estimator.hpp"
#include "avfed/models/guidance.hpp"

using namespace avfed::models;

namespace {
constexpr double kDeg = std::numbers::pi / 180.0;

void BM_EstimatorKalmanPredict(benchmark::State& st) {
  estimator::EstimatorConfig c;
  c.model = estimator::EstimatorModel::kKalman;
  c.kalman.navigator.model = navigator::NavModel::kSevenState;
  const estimator::Estimator e(c);
  auto s = e.InitialState();
  estimator::EstimatorInputs in;
  in.navigator.lat_rad = 40.64 * kDeg;
  in.navigator.lon_rad = -74.05 * kDeg;
  in.navigator.z_m = -400;
  in.navigator.v_east_mps = 30;
  (void)e.Step(in, 0.0, 0.0, s);
  long k = 1;
  for (auto _ : st) benchmark::DoNotOptimize(e.Step(in, k++ / 32.0, 1.0 / 32.0, s));
}
BENCHMARK(BM_EstimatorKalmanPredict);

void BM_GuidanceEnroute(benchmark::State& st) {
  guidance::GuidanceConfig c;
  c.waypoints = {{40.64 * kDeg, -74.067 * kDeg, -426.7, 30.48},
                 {40.64 * kDeg, -74.04 * kDeg, -335.3, 24.38},
                 {40.66 * kDeg, -74.025 * kDeg, -243.8, 19.8}};
  const guidance::Guidance g(c);
  auto s = g.InitialState();
  guidance::GuidanceInputs in;
  in.lat_rad = 40.64 * kDeg;
  in.lon_rad = -74.06 * kDeg;
  in.altitude_down_m = -420;
  in.velocity_ned_mps = {0, 30, 0};
  long k = 0;
  for (auto _ : st) benchmark::DoNotOptimize(g.Step(in, k++ / 32.0, 1.0 / 32.0, s));
}
BENCHMARK(BM_GuidanceEnroute);

void BM_ControlComputer(benchmark::State& st) {
  control::ControlConfig c;
  c.table = std::make_shared<const avfed::models::helicopter::StabderTable>(avfed::model_config::ReadStabderTable(
      std::string(AVFED_BENCH_SOURCE_DIR) + "/models/helicopter/data/stabder_table.toml"));
  const control::ControlComputer cc(c);
  auto s = cc.InitialState();
  control::ControlInputs in;
  in.schedule_airspeed_mps = 27.0;
  in.velocity_error_body_mps = {0.1, 0.0, 0.05};
  long k = 0;
  for (auto _ : st) benchmark::DoNotOptimize(cc.Step(in, k++ / 32.0, 1.0 / 32.0, s));
}
BENCHMARK(BM_ControlComputer);

void BM_Cockpit(benchmark::State& st) {
  const cockpit::Cockpit ck(cockpit::CockpitConfig{});
  auto s = ck.InitialState();
  cockpit::CockpitInputs in;
  in.velocity_body_mps = {30, 0, 1};
  in.true_airspeed_mps = 30;
  in.height_m = 400;
  long k = 0;
  for (auto _ : st) benchmark::DoNotOptimize(ck.Step(in, k++ / 32.0, 1.0 / 32.0, s));
}
BENCHMARK(BM_Cockpit);
}  // namespace

BENCHMARK_MAIN();
