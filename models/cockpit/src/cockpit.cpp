#include "avfed/models/cockpit.hpp"

#include <cmath>
#include <numbers>

#include "avfed/models/sensor_errors.hpp"

namespace avfed::models::cockpit {

double StandardDensity(double height_m, double rho0) {
  // US Standard Atmosphere 1976, troposphere: T0 = 288.15 K, lapse L = 0.0065 K/m,
  // exponent g0 M0 / (R* L) = 5.255877 (NOAA-S/T 76-1562, table 4 constants).
  constexpr double kT0 = 288.15, kLapse = 0.0065, kExponent = 5.255877;
  const double h = std::fmin(std::fmax(height_m, -1000.0), 11000.0);
  const double theta = (kT0 - kLapse * h) / kT0;
  return rho0 * std::pow(theta, kExponent - 1.0);
}

Cockpit::Cockpit(const CockpitConfig& c) : c_(c) {
  if (!(c.sea_level_density_kgpm3 > 0.0)) ConfigFail("cockpit", "sea_level_density_kgpm3", "must be > 0");
  if (!(c.rate_hz >= 0.0)) ConfigFail("cockpit", "rate_hz", "must be >= 0");
}

CockpitOutput Cockpit::Step(const CockpitInputs& in, double /*time_s*/, double dt_s, CockpitState& s) const {
  CockpitOutput o;
  const double rho0 = c_.sea_level_density_kgpm3;
  o.air_density_kgpm3 = c_.standard_atmosphere ? StandardDensity(in.height_m, rho0) : rho0;
  o.indicated_airspeed_mps = in.true_airspeed_mps * std::sqrt(o.air_density_kgpm3 / rho0);  // (49)
  const double st = std::sin(in.pitch_rad), ct = std::cos(in.pitch_rad);
  const double sp = std::sin(in.roll_rad), cp = std::cos(in.roll_rad);
  const auto& v = in.velocity_body_mps;
  o.rate_of_climb_mps = v[0] * st - v[1] * ct * sp - v[2] * ct * cp;  // (50)
  if (!s.started) {
    s.started = true;
    s.altimeter_m = in.height_m + c_.altimeter_offset_m;
  } else {
    s.altimeter_m += 0.5 * (s.last_rate_of_climb_mps + o.rate_of_climb_mps) * dt_s;  // (51)
  }
  s.last_rate_of_climb_mps = o.rate_of_climb_mps;
  o.altimeter_m = s.altimeter_m;
  o.pitch_bar_rad = in.pitch_rad;                                                                 // (52)
  o.horizon_bank_rad = std::asin(ct * sp);                                                        // (53)
  o.rate_of_turn_radps = in.yaw_rate_radps;                                                       // (54)
  o.ball_bank_rad = std::atan2(in.specific_force_body_mps2[1], -in.specific_force_body_mps2[2]);  // (55)
  const double two_pi = 2.0 * std::numbers::pi;
  double h = std::fmod(in.yaw_rad + c_.compass_variation_rad, two_pi);  // (56)
  if (h < 0.0) h += two_pi;
  o.compass_heading_rad = h;
  return o;
}

}  // namespace avfed::models::cockpit
