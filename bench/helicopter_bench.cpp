// Helicopter step cost per 32 Hz frame, winds step cost, one nonlinear tandem-model evaluation and
// the STABDER table generation time.
#include <benchmark/benchmark.h>

#include <string>

#include "avfed/models/helicopter/helicopter.hpp"
#include "avfed/fedkit/scenario.hpp"
#include "avfed/model_config/common.hpp"
#include "avfed/model_config/helicopter_config.hpp"
#include "avfed/models/winds/winds.hpp"
#include "avfed/stabder/trim.hpp"

namespace mh = avfed::models::helicopter;
namespace st = avfed::stabder;

namespace {
const std::string kData = std::string(AVFED_BENCH_SOURCE_DIR) + "/models/helicopter/data/";
}

static void BM_HelicopterStep32Hz(benchmark::State& state) {
  const auto m = avfed::model_config::LoadHelicopterModel(kData + "ch47b.toml", kData + "stabder_table.toml");
  mh::InitialConditions ic;
  ic.latitude = 0.709;
  ic.groundspeed = 30;
  auto s = m.Initialize(ic, Eigen::Vector3d::Zero(), 0);
  const auto s0 = s;
  mh::HelicopterInputs in;
  in.stick_valid = true;
  in.stick_m = s.op.sticks;
  std::int64_t k = 0;
  for (auto _ : state) {
    if (k % 3200 == 0) s = s0;  // stay near trim (the bare airframe is unstable)
    benchmark::DoNotOptimize(m.Step(in, static_cast<double>(k % 3200) / 32.0, 1.0 / 32, s));
    ++k;
  }
}
BENCHMARK(BM_HelicopterStep32Hz);

static void BM_WindsModel3Step(benchmark::State& state) {
  avfed::models::winds::WindConfig c;
  c.model = 3;
  c.shear = {{0, 3.05, 3.14159}, {304.8, 6.1, 4.1}};
  c.horizontal_speed.sigma = 1;
  c.horizontal_direction.sigma = 0.1;
  c.vertical_speed.sigma = 0.5;
  c.gust_sigma_horizontal = 0.5;
  c.gust_sigma_vertical = 0.3;
  const avfed::models::winds::WindModel w(c);
  avfed::models::winds::WindState s;
  std::int64_t k = 0;
  for (auto _ : state) benchmark::DoNotOptimize(w.Step({-300, 30}, k++, 1.0 / 32, s));
}
BENCHMARK(BM_WindsModel3Step);

static void BM_TandemModelEvaluate(benchmark::State& state) {
  const auto pf = avfed::fedkit::LoadConfigFile(kData + "ch47b.toml");
  const st::TandemModel m(st::TandemParameters::FromFile(pf));
  const auto trim = st::Trim(m, {60 * st::kKnot, 0});
  for (auto _ : state) {
    st::RotorStates r = trim.rotor;
    benchmark::DoNotOptimize(
        m.Evaluate(trim.air_velocity_body + Eigen::Vector3d(0.3, 0, 0), Eigen::Vector3d::Zero(), trim.sticks, r));
  }
}
BENCHMARK(BM_TandemModelEvaluate);

static void BM_StabderTableGeneration(benchmark::State& state) {
  const auto pf = avfed::fedkit::LoadConfigFile(kData + "ch47b.toml");
  const st::TandemModel m(st::TandemParameters::FromFile(pf));
  for (auto _ : state)
    benchmark::DoNotOptimize(st::BuildTable(m, avfed::model_config::ParameterNumbers(pf, "stabder.airspeeds_kt"),
                                            avfed::model_config::ParameterNumbers(pf, "stabder.descent_rates"), false));
}
BENCHMARK(BM_StabderTableGeneration)->Iterations(1)->Unit(benchmark::kSecond);

BENCHMARK_MAIN();
