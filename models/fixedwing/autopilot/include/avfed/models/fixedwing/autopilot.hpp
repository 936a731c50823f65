// A fixed-wing automatic pilot (the automatic pilots Whirlwind Summary Report 1 asks the analyzer
// to take): altitude, heading and airspeed hold, the memo's waypoint following, a take-off and a
// landing. Classical cascaded loops on the vehicle's measured state:
//   height  -> climb rate -> pitch attitude -> elevator (pitch-rate damping, integral trim),
//   heading -> bank angle -> aileron (roll-rate damping), rudder against sideslip,
//   airspeed -> throttle (integral trim).
// The loops engage on the controls the airplane holds at the first step (no bump). A time-tagged
// list of segments changes the targets or the mode during the run. Pure C++: no DDS, no TOML.
#pragma once
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

namespace avfed::models::fixedwing {

enum class AutopilotMode {
  kHold = 0,       // hold the segment's height, heading and airspeed
  kWaypoints = 1,  // fly to each waypoint in turn (heading to it, its height and airspeed)
  kTakeoff = 2,    // full throttle, rotate at the rotation speed, climb out, then hold
  kLanding = 3,    // descend on the glide path, flare, throttle idle, brake on the ground
  kManual = 4,     // the segment's surfaces and throttle as given (a scripted pilot)
};

struct AutopilotGains {
  // Vertical: climb-rate command per m of height error, pitch per m/s of climb-rate error
  // (proportional and integral), elevator per rad of pitch error, per rad/s of pitch rate.
  double climb_per_height = 0.15;  // 1/s
  double max_climb_mps = 5, max_descent_mps = 5;
  double pitch_per_climb = 0.02, pitch_per_climb_integral = 0.004;  // rad per m/s, per m
  double max_pitch_rad = 0.26, min_pitch_rad = -0.17;
  double elevator_per_pitch = 1.2, elevator_per_pitch_rate = 0.35, elevator_per_pitch_integral = 0.3;
  // Lateral: bank per rad of heading error, aileron per rad of bank error and per rad/s of roll
  // rate, rudder per rad of sideslip; on the ground rudder steers the heading.
  double bank_per_heading = 1.5, max_bank_rad = 0.44;
  double aileron_per_bank = 0.8, aileron_per_roll_rate = 0.15;
  double rudder_per_sideslip = 0.5, rudder_per_heading_ground = 2.0, rudder_per_yaw_rate_ground = 0.5;
  // Speed: throttle per m/s of airspeed error, and its integral per m.
  double throttle_per_airspeed = 0.08, throttle_per_airspeed_integral = 0.01;
  double elevator_limit_rad = 0.35, aileron_limit_rad = 0.3, rudder_limit_rad = 0.3;
};

struct Waypoint {
  double latitude_rad = 0, longitude_rad = 0;
  double height_m = 0;  // above the surface
  double airspeed_mps = 0;
};

// From start_s on (until the next segment), the mode and its targets. Unused targets are ignored.
struct AutopilotSegment {
  double start_s = 0;
  AutopilotMode mode = AutopilotMode::kHold;
  double height_m = 0, heading_rad = 0, airspeed_mps = 0;
  // Manual: surfaces and throttle (rad, fraction); a pitch target instead of the elevator when
  // `hold_pitch` (a slow pull to the stall is a pitch ramp to pitch_rad at pitch_rate_radps).
  double elevator_rad = 0, aileron_rad = 0, rudder_rad = 0, throttle = 0;
  bool hold_pitch = false;
  double pitch_rad = 0, pitch_rate_radps = 0;
  bool hold_wings_level = true;  // manual: the roll loop keeps the wings level
  double flap_rad = 0, gear_down = 1;
};

struct TakeoffConfig {
  double rotation_airspeed_mps = 0;  // V_R: the elevator rotates the airplane from here
  double rotation_pitch_rad = 0.14;  // pitch held from rotation until the climb-out height
  double climb_airspeed_mps = 0;     // climb-out speed (V_2)
  double climb_out_height_m = 15;    // above the field: from here the hold takes over
  double flap_retract_height_m = 100;
};

struct LandingConfig {
  double glide_path_rad = 0.0524;       // 3 deg
  double flare_height_m = 8;            // wheel height where the flare begins
  double flare_sink_per_height = 0.35;  // 1/s: commanded sink rate = this x wheel height in the flare
  double min_sink_mps = 0.3;
  double brake = 0.6;  // brake pressure fraction after touchdown
  double brake_delay_s = 2;
};

struct AutopilotConfig {
  double field_height_m = 0;  // the field's height above the surface (the airplane's wheel datum)
  AutopilotGains gains;
  std::vector<AutopilotSegment> segments;  // sorted by start_s, the first at 0
  std::vector<Waypoint> waypoints;
  double capture_radius_m = 300;  // a waypoint is reached within this horizontal distance
  TakeoffConfig takeoff;
  LandingConfig landing;
  double earth_radius_m = 6378163.1;  // TM X-3491's spherical Earth, for the waypoint bearings
  // Pilot stick to surface: rad (or throttle fraction) per m of stick displacement.
  double stick_elevator_rad_per_m = 2.0, stick_aileron_rad_per_m = 2.0, stick_rudder_rad_per_m = 3.0;
  double stick_throttle_per_m = 4.0;
  // Throws AutopilotConfigError "<key>: why".
  void Validate() const;
};

class AutopilotConfigError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

// The vehicle as the autopilot measures it (vehicle interface fields).
struct AutopilotInputs {
  double latitude_rad = 0, longitude_rad = 0;
  double height_m = 0;  // c.g. above the surface
  double climb_rate_mps = 0;
  double airspeed_mps = 0;
  double roll_rad = 0, pitch_rad = 0, yaw_rad = 0;
  double p_radps = 0, q_radps = 0, r_radps = 0;
  double sideslip_rad = 0;
  bool on_ground = false;
  double wheel_height_m = 0;  // main wheels above the field
  bool have_status = false;   // the fields below are the airplane's (else unknown)
  // The controls the airplane holds (for the bumpless engagement at the first step).
  double elevator_rad = 0, aileron_rad = 0, rudder_rad = 0, throttle = 0, flap_rad = 0, gear_down = 1;
  // The pilot's stick displacements (m, PilotStick order: longitudinal forward, collective up,
  // lateral right, pedal right) and which channels the pilot holds (else they add).
  bool have_pilot = false;
  double pilot_stick_m[4] = {0, 0, 0, 0};
  bool pilot_engaged[4] = {false, false, false, false};
};

struct AutopilotOutputs {
  double elevator_rad = 0, aileron_rad = 0, rudder_rad = 0, throttle = 0;
  double flap_rad = 0, gear_down = 1, brake_left = 0, brake_right = 0;
  AutopilotMode mode = AutopilotMode::kHold;
  int segment = 0;
  int waypoint = -1;  // the waypoint flown to (-1: none)
  double height_command_m = 0, heading_command_rad = 0, airspeed_command_mps = 0;
  double climb_command_mps = 0, pitch_command_rad = 0, bank_command_rad = 0;
};

struct AutopilotState {
  bool engaged = false;
  double pitch_integral = 0;     // elevator trim, rad
  double climb_integral = 0;     // pitch trim, rad
  double throttle_integral = 0;  // throttle trim
  double pitch_ramp_rad = 0;     // manual pitch ramp's current target
  int segment = -1;
  int waypoint = 0;
  bool waypoints_done = false;  // the last waypoint reached: hold its height on the last bearing
  double final_heading_rad = 0;
  double aileron_trim = 0, rudder_trim = 0;  // the engaged lateral controls, held as offsets
  bool rotated = false, climbed_out = false;
  double touchdown_time_s = -1;
  std::int64_t steps = 0;
};

class Autopilot {
 public:
  explicit Autopilot(AutopilotConfig c);  // validates
  AutopilotOutputs Step(const AutopilotInputs& in, double time_s, double dt_s, AutopilotState& s) const;
  const AutopilotConfig& config() const { return c_; }

  // Horizontal distance (m) and bearing from north (rad) from one point to another on the
  // spherical Earth (equirectangular: the legs are a few kilometres).
  static void DistanceAndBearing(double lat0, double lon0, double lat1, double lon1, double radius_m,
                                 double& distance_m, double& bearing_rad);

 private:
  AutopilotConfig c_;
};

const char* ModeName(AutopilotMode m);

}  // namespace avfed::models::fixedwing
