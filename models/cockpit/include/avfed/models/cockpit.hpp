// Cockpit instruments (MIT Project Whirlwind Summary Report 1, 1946, appendix "Instrument
// equations", eqs. (49)-(56)). Pure model: no DDS, no wall clock.
//
//   (49) airspeed indicator: the report reads the meter from the indicated airspeed and altitude
//        (V_c = f55(I.A.S., h)); we publish the equivalent airspeed V_i = V_true sqrt(rho / rho0)
//        (incompressible pitot-static reading), rho from the U.S. Standard Atmosphere 1976
//        troposphere (NOAA-S/T 76-1562, eqs. 23 and 42: T = T0 - L h, rho = rho0 (T / T0)^(g0 M / (R* L) - 1)).
//   (50) rate of climb RC = u sin(theta) - v cos(theta) sin(phi) - w cos(theta) cos(phi)
//        (body velocity components u, v, w; equals -V_down).
//   (51) altimeter h = integral of RC dt (trapezoidal rule per step, started at the input height).
//   (52) pitch bar of the gyro horizon = theta.
//   (53) bank angle of the gyro horizon = asin(cos(theta) sin(phi)).
//   (54) rate of turn = heading rate psi-dot (the report's alpha-dot; turn needle).
//   (55) ball bank angle mu' = atan(a_y / a_z) with the body specific forces (accelerometer
//        readings); a_z is negative (up) in level flight, so mu' = atan2(f_y, -f_z): zero in a
//        coordinated turn, positive when the ball is out to the right.
//   (56) compass heading = psi (+ a configurable variation), wrapped to [0, 2 pi).
#pragma once
#include <array>
#include <string_view>

namespace avfed::models::cockpit {

struct CockpitConfig {
  bool enabled = true;
  double rate_hz = 0.0;
  double sea_level_density_kgpm3 = 1.225;  // rho0 (US Std. Atm. 1976)
  bool standard_atmosphere = true;         // false: rho = rho0 at every height
  double altimeter_offset_m = 0.0;         // altimeter setting error added to the initial height
  double compass_variation_rad = 0.0;      // added to psi (eq. 56)
};

struct CockpitInputs {
  std::array<double, 3> velocity_body_mps{};  // ground velocity, body axes (u, v, w)
  double true_airspeed_mps = 0.0;
  double height_m = 0.0;  // height above the datum (= -Z), for density and start
  double roll_rad = 0.0, pitch_rad = 0.0, yaw_rad = 0.0;
  double yaw_rate_radps = 0.0;  // Euler heading rate psi-dot
  std::array<double, 3> specific_force_body_mps2{0.0, 0.0, -9.80665};
};

struct CockpitOutput {
  double indicated_airspeed_mps = 0, rate_of_climb_mps = 0, altimeter_m = 0;
  double pitch_bar_rad = 0, horizon_bank_rad = 0, rate_of_turn_radps = 0;
  double ball_bank_rad = 0, compass_heading_rad = 0, air_density_kgpm3 = 0;
};

struct CockpitState {
  bool started = false;
  double altimeter_m = 0.0;
  double last_rate_of_climb_mps = 0.0;
};

// US Standard Atmosphere 1976 density below 11 km (geopotential height ~ geometric here).
double StandardDensity(double height_m, double rho0 = 1.225);

class Cockpit {
 public:
  explicit Cockpit(const CockpitConfig& c);  // throws ConfigError (key "cockpit.<key>")
  const CockpitConfig& config() const { return c_; }
  CockpitState InitialState() const { return {}; }
  CockpitOutput Step(const CockpitInputs& in, double time_s, double dt_s, CockpitState& s) const;

 private:
  CockpitConfig c_;
};

}  // namespace avfed::models::cockpit
