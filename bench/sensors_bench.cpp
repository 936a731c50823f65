// Cost per call of the sensor, navaid and navigator models (Google Benchmark), error models on.
#include <benchmark/benchmark.h>

#include <numbers>

#include "avfed/models/imu.hpp"
#include "avfed/models/navaid.hpp"
#include "avfed/models/navigator.hpp"
#include "avfed/models/onboard_sensors.hpp"

using namespace avfed::models;

namespace {
constexpr double kDeg = std::numbers::pi / 180.0;

navaid::NavaidInputs Aircraft() {
  navaid::NavaidInputs in;
  in.lat_rad = in.desired_lat_rad = 40.64 * kDeg;
  in.lon_rad = in.desired_lon_rad = -74.05 * kDeg;
  in.z_m = in.desired_z_m = -400;
  return in;
}

void BM_ImuRateGyroError(benchmark::State& st) {
  imu::ImuConfig c;
  c.kind = imu::Kind::kRateGyro;
  c.errors.model = ErrorModel::kError;
  c.errors.bias_sigma = {1e-4, 1e-4, 1e-4};
  c.errors.noise_sigma = {1e-4, 1e-4, 1e-4};
  c.errors.scale_sigma_pct = {2, 2, 2};
  imu::ImuModule m(c, {1, "bench"});
  auto s = m.InitialState();
  imu::ImuInputs in{{0.01, 0.02, 0.03}};
  for (auto _ : st) benchmark::DoNotOptimize(m.Step(in, 0, 1, s));
}
BENCHMARK(BM_ImuRateGyroError);

void BM_ImuPerfect(benchmark::State& st) {
  imu::ImuModule m(imu::ImuConfig{}, {1, "bench"});
  auto s = m.InitialState();
  imu::ImuInputs in{{0.01, 0.02, 0.03}};
  for (auto _ : st) benchmark::DoNotOptimize(m.Step(in, 0, 1, s));
}
BENCHMARK(BM_ImuPerfect);

void BM_AirDataError(benchmark::State& st) {
  sensors::AirDataConfig c;
  c.errors.model = ErrorModel::kError;
  c.errors.noise_sigma.fill(0.1);
  c.errors.bias_sigma.fill(0.1);
  sensors::AirDataSensor m(c, {1, "bench"});
  auto s = m.InitialState();
  for (auto _ : st) benchmark::DoNotOptimize(m.Step({30, 1, 2, -400, 0.05, 0.01}, 0, 1, s));
}
BENCHMARK(BM_AirDataError);

void BM_HeadingReferenceError(benchmark::State& st) {
  sensors::HeadingConfig c;
  c.errors.model = ErrorModel::kError;
  c.errors.noise_sigma.fill(0.01);
  sensors::HeadingReferenceSensor m(c, {1, "bench"});
  auto s = m.InitialState();
  for (auto _ : st) benchmark::DoNotOptimize(m.Step({20, 15}, 0, 1, s));
}
BENCHMARK(BM_HeadingReferenceError);

void BM_DmeThreeStations(benchmark::State& st) {
  navaid::DmeConfig c;
  c.model = navaid::NavaidModel::kWithNominal;
  for (double d : {0.0, 0.1, 0.2}) {
    navaid::DmeStation s;
    s.position = s.estimated = {(40.6 + d) * kDeg, (-74.0 - d) * kDeg, 10};
    s.bias_sigma_m = 30;
    s.noise_sigma_m = 15;
    c.stations.push_back(s);
  }
  navaid::DmeModel m(c, {1, "bench"});
  auto s = m.InitialState();
  const auto in = Aircraft();
  double t = 0;
  for (auto _ : st) benchmark::DoNotOptimize(m.Step(in, t += 1, 1, s));
}
BENCHMARK(BM_DmeThreeStations);

void BM_Mls(benchmark::State& st) {
  navaid::MlsConfig c;
  c.model = navaid::NavaidModel::kWithNominal;
  c.station.azimuth_antenna = c.station.estimated_azimuth_antenna = {40.6 * kDeg, -74.0 * kDeg, 5};
  c.station.centerline_rad = 330 * kDeg;
  c.azimuth_noise_sigma_rad = c.elevation_noise_sigma_rad = 1e-3;
  navaid::MlsModel m(c, {1, "bench"});
  auto s = m.InitialState();
  const auto in = Aircraft();
  for (auto _ : st) benchmark::DoNotOptimize(m.Step(in, 0, 1, s));
}
BENCHMARK(BM_Mls);

void BM_RangeDifference(benchmark::State& st) {
  navaid::RangeDifferenceConfig c;
  c.model = navaid::NavaidModel::kWithNominal;
  c.master.position = c.master.estimated = {41 * kDeg, -66 * kDeg, 0};
  c.slaves[0].position = c.slaves[0].estimated = {32 * kDeg, -64.8 * kDeg, 0};
  c.slaves[1].position = c.slaves[1].estimated = {46.8 * kDeg, -82.2 * kDeg, 0};
  c.noise_sigma_m = 50;
  c.correlated_sigma_m = 300;
  c.correlated_tau_s = 600;
  navaid::RangeDifferenceModel m(c, {1, "bench"});
  auto s = m.InitialState();
  const auto in = Aircraft();
  double t = 0;
  for (auto _ : st) benchmark::DoNotOptimize(m.Step(in, t += 0.1, 0.1, s));
}
BENCHMARK(BM_RangeDifference);

void BM_Navigator(benchmark::State& st) {
  navigator::NavigatorConfig c;
  c.model = static_cast<navigator::NavModel>(st.range(0));
  c.initial_tilt_rad = {1e-6, 0, 0};
  navigator::Navigator m(c);
  auto s = m.InitialState();
  navigator::NavigatorInputs in;
  in.lat_rad = 40.64 * kDeg;
  in.lon_rad = -74.05 * kDeg;
  in.z_m = -400;
  in.v_north_mps = 20;
  in.v_east_mps = 10;
  in.accel_error_b = Eigen::Vector3d(0.003048, 0, 0);
  double t = 0;
  for (auto _ : st) benchmark::DoNotOptimize(m.Step(in, t += 1.0 / 32, 1.0 / 32, s));
}
BENCHMARK(BM_Navigator)->Arg(1)->Arg(2)->Arg(3);

}  // namespace

BENCHMARK_MAIN();
