// Guidance system (NASA TM X-3491, "Guidance System"). Pure model: no DDS.
//
// Model pairs (nominal trajectory + steering laws):
//   "enroute" (pair 1, default): up to 10 waypoints. Submodules as in the memo:
//     LEGSWCH  leg k flies from waypoint k to k+1; the leg switches when the along-track distance to
//              go is <= the fly-by turn lead d = R tan(|dchi| / 2), R = V^2 / (g tan(phi_max)) at the
//              waypoint's velocity, plus the roll-in anticipation 0.5 V phi_max / roll_rate_limit
//              (0 at the last waypoint: switch when it is passed).
//     VELCOM   commanded groundspeed moves from the leg's start velocity to the end waypoint's
//              velocity at a bounded rate (acceleration_limit, default 0.3 m/s^2).
//     CLIMB    "descend now, then level off": from the start of the leg the reference altitude moves
//              toward the leg's end-waypoint altitude at the nominal rate (climb_rate_mps, 10 ft/s
//              in the memo's run; with waypoint_descent_rates, the start waypoint's own rate), and
//              captures it exponentially (altitude_capture_gain_per_s); the nominal rate moves at
//              most at climb_acceleration_mps2, so the rate command is continuous:
//              zdot_nom -> sign(dz) min(rate, k_c |dz|), dz = z_next - z_ref.
//     ALTHOLD  altitude-hold steering: zdot_cmd = zdot_nom + k_h (z_ref - z),
//              |zdot_cmd| <= climb_rate_limit_mps.
//     LATTURN  target track = leg course + cross-track correction -atan(y / lookahead) (at most
//              max_intercept; off during the fly-by turn). Desired track rate = track_gain x
//              track error (+ the spiral's V/R feed-forward), at most V/R (fly-by arc) or
//              g tan(phi_max)/V; the bank command moves toward atan(V rate / g) at the roll-rate
//              limit (5 deg/s) and the track at the coordinated-turn rate g tan(bank)/V, so the
//              bank, track and heading commands are continuous.
//     PSITION  nominal position = the aircraft's projection on the current leg, nominal altitude.
//   "spiral_descent" (pair 2): the same enroute legs, then (after the last waypoint, or at once with
//     one waypoint) a descending circle about the spiral centre: groundspeed from the wind triangle
//     for the commanded airspeed along the circle's tangent, track = tangent + radial correction
//     atan((r - R) / lookahead) toward the circle, nominal turn rate V/R (bank atan(V^2/(g R))),
//     descent at descent_rate from the entry altitude to final_height above the pad; at that height
//     the circle is held until the pad lies within 30 deg of the upwind direction (with a wind of
//     more than 1 m/s), so the final approach is flown into the wind; then straight to the pad on
//     a braking curve (groundspeed min(V, sqrt(2 a d), k d), a = approach_deceleration, k =
//     approach_gain_per_s) descending to hover_height at final_descent_rate, and a hover over the
//     pad (position held by the same law, heading into the wind).
//     Ref.: Hoffman & Hollister, "A Spiral Guidance Approach Concept for Commercial VTOL
//     Operations", NASA CR-132651, 1975 (memo ref. 5).
// Overrides: ATC then pilot commands replace the automatic targets channel by channel (pilot
// highest); they still obey the acceleration, turn-rate and climb-rate bounds.
// Heading command (heading_mode): "track" (the memo's, default): the commanded ground track; the
// crosswind is held by sideslip and bank. "crab": the direction of the commanded air velocity
// (track corrected for the wind). Both rate limited (10 deg/s). In the final approach and the
// hover, and below 5 m/s of commanded groundspeed, the nose is put into the relative wind (the
// crab law), held when the commanded airspeed is below 5 m/s.
// Velocity perturbation commands: dV_n = V_cmd - V_est (geographic), dV_b = C_n^b dV_n with the
// estimated attitude (memo "Guidance System").
// Geometry: each leg is flown in the local north-east plane of its start waypoint (flat-Earth
// projection n = R dL, e = R cos(L0) dlambda; legs are a few km, error < 1e-3 relative).
#pragma once
#include <array>
#include <cstdint>
#include <limits>
#include <numbers>
#include <string_view>
#include <vector>

namespace avfed::models::guidance {

inline constexpr std::size_t kMaxWaypoints = 10;
inline constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

enum class GuidanceModel { kEnroute = 1, kSpiralDescent = 2 };
enum class Phase { kEnroute = 0, kSpiral = 1, kFinal = 2, kHover = 3, kComplete = 4 };
enum class HeadingMode { kTrack = 0, kCrab = 1 };
enum class Source { kAuto = 0, kAtc = 1, kPilot = 2 };

struct Waypoint {
  double lat_rad = 0, lon_rad = 0;
  double altitude_down_m = 0;      // Z positive down (memo sign: negative = above)
  double velocity_mps = 0;         // desired groundspeed
  double descent_rate_mps = kNaN;  // optional, positive down: the CLIMB rate of the leg starting here,
                                   // used with GuidanceConfig::waypoint_descent_rates (its magnitude)
  double time_s = kNaN;            // optional nominal time (idem)
};

struct SpiralConfig {
  double pad_lat_rad = 0, pad_lon_rad = 0, pad_altitude_down_m = 0;
  double centre_lat_rad = kNaN, centre_lon_rad = kNaN;  // default: the pad
  double airspeed_mps = 20.0;                           // default ~39 kt
  double radius_m = 400.0;                              // default
  int direction = 1;                                    // +1 right (clockwise from above), -1 left; default right
  double descent_rate_mps = 2.54;                       // 500 ft/min, positive down
  double final_height_m = 30.0;                         // height above the pad where the spiral ends
  double hover_height_m = 10.0;         // the hover over the pad (out of ground effect: the model has none)
  double final_descent_rate_mps = 1.0;  // final approach: final_height -> hover_height
  double approach_gain_per_s = 0.1;     // final approach and hover: groundspeed k x distance near the pad
  double approach_deceleration_mps2 = 0.5;  // final approach braking curve sqrt(2 a d)
};

struct GuidanceConfig {
  bool enabled = true;
  double rate_hz = 0.0;
  GuidanceModel model = GuidanceModel::kEnroute;
  std::vector<Waypoint> waypoints;
  double max_bank_rad = 20.0 * std::numbers::pi / 180.0;
  double acceleration_limit_mps2 = 0.3;
  double climb_rate_mps = 3.048;              // CLIMB nominal rate (10 ft/s, the memo's run)
  bool waypoint_descent_rates = false;        // fly each leg at its start waypoint's descent_rate_mps
  double altitude_capture_gain_per_s = 0.15;  // CLIMB: capture of the next altitude (k r <= the onset)
  double climb_acceleration_mps2 = 0.5;       // CLIMB: onset of the nominal rate (0.05 g)
  double climb_rate_limit_mps = 5.08;         // 1000 ft/min (inside the STABDER table's +-10.16 m/s)
  double altitude_gain_per_s = 0.2;           // ALTHOLD
  HeadingMode heading_mode = HeadingMode::kTrack;
  double lookahead_m = 300.0;
  double max_intercept_rad = 30.0 * std::numbers::pi / 180.0;
  double roll_rate_limit_rad_s = 5.0 * std::numbers::pi / 180.0;      // bank command rate limit
  double track_gain_per_s = 0.5;                                      // track error -> track rate
  double heading_rate_limit_rad_s = 10.0 * std::numbers::pi / 180.0;  // heading command rate limit
  double gravity_mps2 = 9.80665;
  double earth_radius_m = 6378163.1;
  SpiralConfig spiral;
  // Which override sources the guidance federate subscribes to (GuidanceOverride topics).
  bool accept_atc_overrides = false;
  bool accept_pilot_overrides = false;
};

// One override source (ATC or pilot): each channel replaces the automatic target when set.
struct Override {
  bool groundspeed_set = false, track_set = false, altitude_set = false, climb_rate_set = false;
  double groundspeed_mps = 0, track_rad = 0, altitude_down_m = 0, climb_rate_mps = 0;
};

// Time-tagged override commands (an ATC profile, or the pilot's guidance commands): each segment
// sets the channels it names for start_s <= t < end_s; later segments win per channel.
struct OverrideSegment {
  double start_s = 0, end_s = 0;
  Override command;
};
struct OverrideScript {
  std::vector<OverrideSegment> segments;
  Override At(double time_s) const;
};
// Scenario check: overrides accepted from a source that has no federate in the run.
// Throws ConfigError "guidance.accept_pilot_overrides: ..." / "guidance.accept_atc_overrides: ...".
void ValidateOverrideSources(const GuidanceConfig& c, bool atc_federate_present, bool pilot_federate_present,
                             std::string_view path = "guidance");

struct GuidanceInputs {
  double lat_rad = 0, lon_rad = 0, altitude_down_m = 0;  // estimated position
  std::array<double, 3> velocity_ned_mps{};              // estimated velocity
  std::array<double, 3> wind_ned_mps{};                  // estimated wind (heading, spiral airspeed)
  double roll_rad = 0, pitch_rad = 0, yaw_rad = 0;       // measured attitude (body rotation)
  Override atc, pilot;
};

struct GuidanceOutput {
  double groundspeed_mps = 0, track_rad = 0, altitude_down_m = 0, climb_rate_mps = 0;
  double bank_rad = 0, heading_rad = 0, turn_rate_radps = 0;
  std::array<double, 3> velocity_ned_mps{};
  std::array<double, 3> velocity_error_body_mps{};
  double nominal_lat_rad = 0, nominal_lon_rad = 0, nominal_altitude_down_m = 0;
  double cross_track_m = 0, along_track_to_go_m = 0;
  double airspeed_mps = 0;  // commanded horizontal airspeed along the heading, signed (schedule)
  double lateral_airspeed_mps = 0;  // commanded air velocity across the heading, positive right (sideslip)
  int leg_index = 0;
  Phase phase = Phase::kEnroute;
  std::array<Source, 4> source{};  // groundspeed, track, altitude, climb rate
};

struct GuidanceState {
  bool started = false;
  int leg = 0;
  Phase phase = Phase::kEnroute;
  double groundspeed_cmd_mps = 0;
  double track_ref_rad = 0;
  bool turning = false;  // flying the fly-by turn after a leg switch
  double bank_cmd_rad = 0;
  bool heading_started = false;
  double heading_cmd_rad = 0;
  double z_ref_m = 0;     // CLIMB / spiral: the reference altitude (ZGSC)
  double zdot_ref_mps = 0;  // its rate (positive down)
};

// CLIMB's rate (magnitude) on the leg starting at waypoint `from`.
double LegClimbRate(const GuidanceConfig& c, std::size_t from);
// Fly-by turn geometry used by LEGSWCH and the validation.
double TurnRadius(const GuidanceConfig& c, double speed_mps);
double LegCourse(const GuidanceConfig& c, std::size_t from);  // rad
double LegLength(const GuidanceConfig& c, std::size_t from);  // m
double TurnLead(const GuidanceConfig& c, std::size_t at);     // m, 0 at the first and last waypoints
// LEGSWCH's switch distance: the turn lead plus the roll-in anticipation 0.5 V phi_max / roll_rate.
double SwitchDistance(const GuidanceConfig& c, std::size_t at);

// Throws ConfigError naming the key: no waypoint or more than 10 ("guidance.waypoints"), enroute
// with one waypoint, a leg shorter than its two turn leads or than the turn radius
// ("guidance.waypoints[k]"), non-positive velocity, spiral radius below the minimum turn radius.
void Validate(const GuidanceConfig& c, std::string_view path = "guidance");

class Guidance {
 public:
  explicit Guidance(const GuidanceConfig& c);  // validates
  const GuidanceConfig& config() const { return c_; }
  GuidanceState InitialState() const { return {}; }
  GuidanceOutput Step(const GuidanceInputs& in, double time_s, double dt_s, GuidanceState& s) const;

 private:
  GuidanceConfig c_;
  double centre_lat_, centre_lon_;
};

double WrapPi(double a);

}  // namespace avfed::models::guidance
