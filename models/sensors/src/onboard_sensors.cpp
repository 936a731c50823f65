#include "avfed/models/onboard_sensors.hpp"

#include <cmath>

namespace avfed::models::sensors {

AirDataSensor::AirDataSensor(const AirDataConfig& c, const RandomContext& rc)
    : c_(c), e_(c.errors, rc, "sensors.air_data", {"u", "v", "w", "baro_z", "alpha", "beta"}) {}

AirDataOutput AirDataSensor::Step(const AirDataInputs& in, double, double, AirDataState& s) const {
  const auto y = e_.Apply({in.u_mps, in.v_mps, in.w_mps, in.z_m, in.alpha_rad, in.beta_rad}, s);
  return {y[0], y[1], y[2], y[3], y[4], y[5]};
}

GroundspeedSensor::GroundspeedSensor(const GroundspeedConfig& c, const RandomContext& rc)
    : c_(c), e_(c.errors, rc, "sensors.groundspeed", {"north", "east", "down"}) {}

GroundspeedOutput GroundspeedSensor::Step(const GroundspeedInputs& in, double, double, GroundspeedState& s) const {
  const auto y = e_.Apply({in.north_mps, in.east_mps, in.down_mps}, s);
  return {y[0], y[1], y[2]};
}

HeadingReferenceSensor::HeadingReferenceSensor(const HeadingConfig& c, const RandomContext& rc)
    : c_(c), e_(c.errors, rc, "sensors.heading_reference", {"track"}, {true}) {}

HeadingOutput HeadingReferenceSensor::Step(const HeadingInputs& in, double, double, HeadingState& s) const {
  // TM X-3491 eq. (3): ground-track angle relative to north.
  return {e_.Apply({std::atan2(in.east_mps, in.north_mps)}, s)[0]};
}

AbsoluteAltitudeSensor::AbsoluteAltitudeSensor(const AbsoluteAltitudeConfig& c, const RandomContext& rc)
    : c_(c), e_(c.errors, rc, "sensors.absolute_altitude", {"z"}) {}

AbsoluteAltitudeOutput AbsoluteAltitudeSensor::Step(const AbsoluteAltitudeInputs& in, double, double,
                                                    AbsoluteAltitudeState& s) const {
  // Z positive down, terrain height positive up: height above terrain h - h_t = -(Z + h_t).
  const double z = in.terrain_height_m == 0.0 ? in.z_m : in.z_m + in.terrain_height_m;
  return {e_.Apply({z}, s)[0]};
}

}  // namespace avfed::models::sensors
