// The memo's example run (TM X-3491 pp. 26-29), sensor side only: rate-gyro scale
// factor 2 %, linear-accelerometer bias 0.003048 m/s^2, seven-state navigator with a 1 urad north
// misalignment, 20 s at 32 Hz, straight level flight north-east at 30.48 m/s. The IMU errors feed
// the navigator as a wrapper would (measured - true, body axes).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numbers>

#include "avfed/models/imu.hpp"
#include "avfed/models/navigator.hpp"

using namespace avfed::models;

TEST(MemoExample, ImuErrorsDriveTheSevenStateNavigator) {
  constexpr double kDeg = std::numbers::pi / 180.0, g = 9.80665, re = 6378163.1;
  imu::ImuConfig gyro = imu::DefaultImuConfig(imu::Kind::kRateGyro);
  gyro.errors.model = ErrorModel::kError;
  gyro.errors.scale_sigma_pct = {2, 2, 2};
  imu::ImuConfig accel = imu::DefaultImuConfig(imu::Kind::kLinearAccel);
  accel.errors.model = ErrorModel::kError;
  accel.errors.bias_sigma = {0.003048, 0.003048, 0.003048};
  const imu::ImuModule gm(gyro, {1977, "rate_gyro"}), am(accel, {1977, "linear_accelerometer"});
  auto gs = gm.InitialState();
  auto as = am.InitialState();
  navigator::NavigatorConfig nc;
  nc.model = navigator::NavModel::kSevenState;
  nc.initial_tilt_rad = {1e-6, 0, 0};
  const navigator::Navigator nav(nc);
  auto ns = nav.InitialState();
  const double heading = 45 * kDeg, v = 30.48, lat0 = 40.64 * kDeg, lon0 = -74.067 * kDeg;
  navigator::NavigatorOutput o;
  for (long k = 0; k <= 20 * 32; ++k) {
    const double t = static_cast<double>(k) / 32.0;
    navigator::NavigatorInputs in;
    in.lat_rad = lat0 + v * std::cos(heading) * t / (re + 426.7);
    in.lon_rad = lon0 + v * std::sin(heading) * t / ((re + 426.7) * std::cos(lat0));
    in.z_m = -426.7;
    in.v_north_mps = v * std::cos(heading);
    in.v_east_mps = v * std::sin(heading);
    in.c_b_n = Eigen::AngleAxisd(heading, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    in.specific_force_b = Eigen::Vector3d(0, 0, -g);
    const std::array<double, 3> rate = {1e-4 * std::sin(t), 1e-4 * std::cos(t), 0.0};  // small manoeuvre
    const auto mg = gm.Step({rate}, t, 1.0 / 32, gs).measured;
    const auto ma = am.Step({{0, 0, -g}}, t, 1.0 / 32, as).measured;
    in.gyro_error_b = Eigen::Vector3d(mg[0] - rate[0], mg[1] - rate[1], mg[2] - rate[2]);
    in.accel_error_b = Eigen::Vector3d(ma[0], ma[1], ma[2] + g);
    o = nav.Step(in, t, 1.0 / 32, ns);
    ASSERT_TRUE(std::isfinite(o.lat_rad) && std::isfinite(o.v_east_mps) && std::isfinite(o.tilt_down_rad));
  }
  const double north_m = o.error(3) * re, east_m = o.error(4) * re * std::cos(lat0);
  std::printf(
      "memo example after 20 s: position error N %.4f m E %.4f m, tilts %.3g %.3g %.3g rad, "
      "accel biases %.5f %.5f m/s^2, gyro scales %.4f %.4f %.4f\n",
      north_m, east_m, o.tilt_north_rad, o.tilt_east_rad, o.tilt_down_rad, as.bias[0], as.bias[1], gs.scale[0],
      gs.scale[1], gs.scale[2]);
  // Over 20 s (<< Schuler period) the bias gives about b t^2 / 2 along its direction.
  const Eigen::Vector3d b_n = Eigen::AngleAxisd(heading, Eigen::Vector3d::UnitZ()).toRotationMatrix() *
                              Eigen::Vector3d(as.bias[0], as.bias[1], 0);
  EXPECT_NEAR(north_m, b_n.x() * 200.0, 0.02 + 0.01 * std::abs(b_n.x() * 200.0));
  EXPECT_NEAR(east_m, b_n.y() * 200.0, 0.02 + 0.01 * std::abs(b_n.y() * 200.0));
  EXPECT_EQ(o.z_m, -426.7);  // no vertical channel
}
