#include "avfed/model_config/estimator_config.hpp"

#include <variant>

#include "avfed/model_config/common.hpp"

namespace avfed::model_config {

namespace es = models::estimator;
namespace nv = models::navaid;

es::EstimatorConfig ReadEstimatorConfig(const fedkit::Config& c, const models::navigator::NavigatorConfig& nav,
                                        const std::vector<nv::NavaidModuleConfig>& navaids) {
  es::EstimatorConfig out;
  out.enabled = c.Bool("enabled", out.enabled);
  out.rate_hz = NonNegative(c, "rate_hz", out.rate_hz);
  const std::string model = c.String("model", "perfect");
  if (model == "perfect") {
    out.model = es::EstimatorModel::kPerfect;
  } else if (model == "pass_through") {
    out.model = es::EstimatorModel::kPassThrough;
  } else if (model == "kalman") {
    out.model = es::EstimatorModel::kKalman;
  } else {
    c.Fail("model", "unknown model \"" + model + "\" (perfect, pass_through, kalman)");
  }
  const std::string wind = c.String("wind", "input");
  if (wind == "input") {
    out.wind = es::WindSource::kInput;
  } else if (wind == "air_data") {
    out.wind = es::WindSource::kAirData;
  } else {
    c.Fail("wind", "unknown wind source \"" + wind + "\" (input, air_data)");
  }
  es::KalmanConfig& k = out.kalman;
  k.navigator = nav;
  for (const auto& m : navaids) {
    if (const auto* d = std::get_if<nv::DmeConfig>(&m.config)) {
      if (d->enabled) k.dme.push_back(*d);
    } else if (const auto* ml = std::get_if<nv::MlsConfig>(&m.config)) {
      if (ml->enabled) k.mls.push_back(*ml);
    } else if (const auto* r = std::get_if<nv::RangeDifferenceConfig>(&m.config)) {
      if (r->enabled) k.range_difference.push_back(*r);
    }
  }
  if (c.Has("kalman")) {
    const fedkit::Config kt = c.Table("kalman");
    k.tilt_sigma_rad = Channels<3>(kt, "tilt_sigma_rad", k.tilt_sigma_rad, true);
    k.position_sigma_m = NonNegative(kt, "position_sigma_m", k.position_sigma_m);
    k.velocity_sigma_mps = NonNegative(kt, "velocity_sigma_mps", k.velocity_sigma_mps);
    k.accel_bias_sigma_mps2 = Channels<3>(kt, "accel_bias_sigma_mps2", k.accel_bias_sigma_mps2, true);
    k.gyro_scale_sigma = Channels<3>(kt, "gyro_scale_sigma", k.gyro_scale_sigma, true);
    k.accel_noise_psd = NonNegative(kt, "accel_noise_psd", k.accel_noise_psd);
    k.gyro_noise_psd = NonNegative(kt, "gyro_noise_psd", k.gyro_noise_psd);
    k.accel_bias_walk_psd = NonNegative(kt, "accel_bias_walk_psd", k.accel_bias_walk_psd);
    k.gyro_scale_walk_psd = NonNegative(kt, "gyro_scale_walk_psd", k.gyro_scale_walk_psd);
    k.dme_sigma_m = kt.Number("dme_sigma_m", k.dme_sigma_m);
    k.mls_azimuth_sigma_rad = kt.Number("mls_azimuth_sigma_rad", k.mls_azimuth_sigma_rad);
    k.mls_elevation_sigma_rad = kt.Number("mls_elevation_sigma_rad", k.mls_elevation_sigma_rad);
    k.rd_sigma_m = kt.Number("rd_sigma_m", k.rd_sigma_m);
    k.gate_nis = kt.Number("gate_nis", k.gate_nis);
    const std::string lin = kt.String("linearize", "estimate");
    if (lin == "estimate") {
      k.linearize = es::Linearization::kEstimate;
    } else if (lin == "nominal") {
      k.linearize = es::Linearization::kNominal;
    } else {
      kt.Fail("linearize", "unknown linearization \"" + lin + "\" (estimate, nominal)");
    }
  }
  CheckedBy(c, [&] { es::Validate(out, c.path()); });
  return out;
}

}  // namespace avfed::model_config
