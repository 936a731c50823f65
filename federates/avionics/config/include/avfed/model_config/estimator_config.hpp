// The estimator's config. [estimator]: enabled, rate_hz, model ("perfect" | "pass_through" |
// "kalman"), wind ("input" | "air_data"); [estimator.kalman]: tilt_sigma_rad[3],
// position_sigma_m, velocity_sigma_mps, accel_bias_sigma_mps2[3], gyro_scale_sigma[3],
// accel_noise_psd, gyro_noise_psd, accel_bias_walk_psd, gyro_scale_walk_psd, dme_sigma_m,
// mls_azimuth_sigma_rad, mls_elevation_sigma_rad, rd_sigma_m, gate_nis, linearize ("estimate" |
// "nominal"). The navigator's and the navaids' configurations are passed in (read by their own
// readers from their federates' tables).
#pragma once
#include <vector>

#include "avfed/fedkit/scenario.hpp"
#include "avfed/models/estimator.hpp"

namespace avfed::model_config {

models::estimator::EstimatorConfig ReadEstimatorConfig(const fedkit::Config& c,
                                                       const models::navigator::NavigatorConfig& nav,
                                                       const std::vector<models::navaid::NavaidModuleConfig>& navaids);

}  // namespace avfed::model_config
