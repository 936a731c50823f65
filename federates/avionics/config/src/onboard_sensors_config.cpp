#include "avfed/model_config/onboard_sensors_config.hpp"

#include "avfed/model_config/common.hpp"

namespace avfed::model_config {

namespace {
template <std::size_t N>
models::sensors::SensorConfig<N> Read(const fedkit::Config& c) {
  models::sensors::SensorConfig<N> out;
  out.enabled = c.Bool("enabled", false);
  out.rate_hz = NonNegative(c, "rate_hz", 0.0);
  out.errors = ChannelErrors<N>(c, true, "");
  return out;
}
}  // namespace

models::sensors::AirDataConfig ReadAirDataConfig(const fedkit::Config& c) { return Read<6>(c); }
models::sensors::GroundspeedConfig ReadGroundspeedConfig(const fedkit::Config& c) { return Read<3>(c); }
models::sensors::HeadingConfig ReadHeadingConfig(const fedkit::Config& c) { return Read<1>(c); }
models::sensors::AbsoluteAltitudeConfig ReadAbsoluteAltitudeConfig(const fedkit::Config& c) { return Read<1>(c); }

OnboardSensorsConfig ReadOnboardSensorsSection(const fedkit::Config& c) {
  OnboardSensorsConfig out;
  out.air_data = ReadAirDataConfig(c.Table("air_data"));
  out.groundspeed = ReadGroundspeedConfig(c.Table("groundspeed"));
  out.heading_reference = ReadHeadingConfig(c.Table("heading_reference"));
  out.absolute_altitude = ReadAbsoluteAltitudeConfig(c.Table("absolute_altitude"));
  return out;
}

}  // namespace avfed::model_config
