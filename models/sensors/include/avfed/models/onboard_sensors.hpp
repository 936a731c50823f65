// Other onboard sensors (NASA TM X-3491, "Other Onboard Sensors"): air data,
// groundspeed, heading reference and absolute altitude. The memo gives perfect models only; each
// here also has the IMU's error scheme (y = S x + bias + noise, avfed/models/sensor_errors.hpp),
// all sigma default 0 => bit-identical to perfect. All modules are off by default (rate 0).
// Altitudes use the navigation-frame convention Z positive down (negative above the datum).
#pragma once
#include <array>

#include "avfed/models/sensor_errors.hpp"

namespace avfed::models::sensors {

// Common configuration of every onboard sensor with N measurements.
template <std::size_t N>
struct SensorConfig {
  bool enabled = false;  // memo: default frequency zero
  double rate_hz = 0.0;
  ChannelErrorConfig<N> errors;  // channels in the order of the Output struct
};

// ---- Air data: channels u, v, w, baro_z, alpha, beta -------------------------------------------
struct AirDataInputs {
  double u_mps = 0, v_mps = 0, w_mps = 0;  // true airspeed along body x, y, z (helicopter airspeeds)
  double z_m = 0;                          // aircraft Z (positive down); barometric altitude truth
  double alpha_rad = 0, beta_rad = 0;      // angle of attack, sideslip (helicopter outputs)
};
struct AirDataOutput {
  double u_mps = 0, v_mps = 0, w_mps = 0, baro_z_m = 0, alpha_rad = 0, beta_rad = 0;
};
using AirDataConfig = SensorConfig<6>;
using AirDataState = ChannelErrorState<6>;
class AirDataSensor {
 public:
  AirDataSensor(const AirDataConfig& c, const RandomContext& rc);
  AirDataState InitialState() const { return e_.InitialState(); }
  AirDataOutput Step(const AirDataInputs& in, double time_s, double dt_s, AirDataState& s) const;
  const AirDataConfig& config() const { return c_; }

 private:
  AirDataConfig c_;
  ChannelErrors<6> e_;
};

// ---- Groundspeed (Doppler): channels north, east, down -----------------------------------------
struct GroundspeedInputs {
  double north_mps = 0, east_mps = 0, down_mps = 0;  // Earth-relative velocity, geographic frame
};
struct GroundspeedOutput {
  double north_mps = 0, east_mps = 0, down_mps = 0;
};
using GroundspeedConfig = SensorConfig<3>;
using GroundspeedState = ChannelErrorState<3>;
class GroundspeedSensor {
 public:
  GroundspeedSensor(const GroundspeedConfig& c, const RandomContext& rc);
  GroundspeedState InitialState() const { return e_.InitialState(); }
  GroundspeedOutput Step(const GroundspeedInputs& in, double time_s, double dt_s, GroundspeedState& s) const;
  const GroundspeedConfig& config() const { return c_; }

 private:
  GroundspeedConfig c_;
  ChannelErrors<3> e_;
};

// ---- Heading reference: ground track = atan2(east, north) (memo eq. (3)); channel track -------
struct HeadingInputs {
  double north_mps = 0, east_mps = 0;
};
struct HeadingOutput {
  double track_rad = 0;  // from north, (-pi, pi]
};
using HeadingConfig = SensorConfig<1>;
using HeadingState = ChannelErrorState<1>;
class HeadingReferenceSensor {
 public:
  HeadingReferenceSensor(const HeadingConfig& c, const RandomContext& rc);
  HeadingState InitialState() const { return e_.InitialState(); }
  HeadingOutput Step(const HeadingInputs& in, double time_s, double dt_s, HeadingState& s) const;
  const HeadingConfig& config() const { return c_; }

 private:
  HeadingConfig c_;
  ChannelErrors<1> e_;
};

// ---- Absolute altitude: Z above the terrain = Z + terrain height; channel z ---------------------
struct AbsoluteAltitudeInputs {
  double z_m = 0;               // aircraft Z, positive down
  double terrain_height_m = 0;  // terrain elevation directly below, positive up (memo default 0)
};
struct AbsoluteAltitudeOutput {
  double z_above_terrain_m = 0;  // positive down: -100 = 100 m above the terrain
};
using AbsoluteAltitudeConfig = SensorConfig<1>;
using AbsoluteAltitudeState = ChannelErrorState<1>;
class AbsoluteAltitudeSensor {
 public:
  AbsoluteAltitudeSensor(const AbsoluteAltitudeConfig& c, const RandomContext& rc);
  AbsoluteAltitudeState InitialState() const { return e_.InitialState(); }
  AbsoluteAltitudeOutput Step(const AbsoluteAltitudeInputs& in, double time_s, double dt_s,
                              AbsoluteAltitudeState& s) const;
  const AbsoluteAltitudeConfig& config() const { return c_; }

 private:
  AbsoluteAltitudeConfig c_;
  ChannelErrors<1> e_;
};

}  // namespace avfed::models::sensors
