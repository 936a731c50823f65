// External navaids (NASA TM X-3491, "External Navaids", eqs. (4)-(9)): DME, MLS and
// range difference (Loran / Omega), two models each. Model 1 ("actual") computes the measurement
// from the actual station and aircraft coordinates plus errors; model 2 ("with_nominal") also
// computes the nominal measurement from the estimated station coordinates and the desired
// aircraft position (no errors), for a filter linearized about a nominal path.
//
// Error draws (avfed/base/random.hpp) are pure functions of (seed, federate, stream, index):
// biases are drawn once (index = station / measurement number), random errors with index = the
// call count kept in the State, so the result never depends on call order.
#pragma once
#include <array>
#include <cstdint>
#include <limits>
#include <numbers>
#include <string>
#include <variant>
#include <vector>

#include "avfed/models/navaid_geometry.hpp"
#include "avfed/base/random.hpp"
#include "avfed/models/sensor_errors.hpp"

namespace avfed::models::navaid {

enum class NavaidModel { kActual = 1, kWithNominal = 2 };

inline constexpr double kForever = std::numeric_limits<double>::infinity();

// Inputs common to every navaid: the helicopter's actual position and (model 2) the guidance's
// desired position. Z positive down (navigation frame).
struct NavaidInputs {
  double lat_rad = 0, lon_rad = 0, z_m = 0;
  double desired_lat_rad = 0, desired_lon_rad = 0, desired_z_m = 0;
};
GeoPoint Aircraft(const NavaidInputs& in);         // {lat, lon, -z}
GeoPoint DesiredAircraft(const NavaidInputs& in);  // {desired_lat, desired_lon, -desired_z}

// ================================ DME (range, eq. (4)) ===========================================
inline constexpr std::size_t kDmeMaxStations = 10;  // per run (memo)
inline constexpr std::size_t kDmeChannels = 3;      // stations measured at once (memo)

struct DmeStation {
  std::string name;
  GeoPoint position;                       // actual coordinates (height positive up)
  GeoPoint estimated;                      // estimated coordinates used for the nominal range (model 2)
  double start_s = 0.0, end_s = kForever;  // the station is measured for start_s <= t <= end_s
  double bias_sigma_m = 0.0, noise_sigma_m = 0.0;
};

struct DmeConfig {
  bool enabled = true;
  double rate_hz = 0.0;
  NavaidModel model = NavaidModel::kActual;
  ErrorModel errors = ErrorModel::kError;  // sigma default 0 => exact ranges
  double max_range_m = 370000.0;           // 200 n.mi. (memo), settable
  double earth_radius_m = kEarthRadiusM;
  std::vector<DmeStation> stations;  // 1 .. 10, at most 3 scheduled at any time
};

struct DmeChannel {
  int station_index = -1;           // index in DmeConfig::stations; -1 = channel unused
  bool valid = false;               // in the time window, in line of sight and within max range
  double range_m = 0.0;             // measured slant range (0 when not valid)
  double nominal_range_m = 0.0;     // model 2: estimated station to desired position
  double last_valid_time_s = -1.0;  // time of the station's last valid measurement (-1: never)
};
struct DmeOutput {
  std::array<DmeChannel, kDmeChannels> channels{};
};
struct DmeState {
  std::uint64_t step = 0;
  std::array<double, kDmeMaxStations> bias_m{};
  std::array<double, kDmeMaxStations> last_valid_time_s{};
};

// Throws ConfigError (key "<path>.stations") for no stations, more than 10, or more than 3 whose
// time windows overlap; also for start > end and negative sigma or range.
void Validate(const DmeConfig& c, std::string_view path);

class DmeModel {
 public:
  DmeModel(const DmeConfig& c, const RandomContext& rc);  // validates (path "navaid.dme")
  const DmeConfig& config() const { return c_; }
  DmeState InitialState() const;
  // Channels take the scheduled stations (start_s <= time_s <= end_s) in list order.
  DmeOutput Step(const NavaidInputs& in, double time_s, double dt_s, DmeState& s) const;

 private:
  DmeConfig c_;
  base::RandomStream bias_;
  std::vector<base::RandomStream> noise_;
};

// ============================ MLS (conical angles, eqs. (5)-(6)) =================================
struct MlsStation {
  GeoPoint azimuth_antenna;     // origin of the MLS frame
  double centerline_rad = 0.0;  // true bearing of the approach centerline, from the antenna outward
  // Elevation antenna relative to the azimuth antenna, along (centerline, right of it, up), m.
  std::array<double, 3> elevation_offset_m{};
  GeoPoint estimated_azimuth_antenna;  // model 2 (the offset and centerline are taken as known)
};

struct MlsConfig {
  bool enabled = true;
  double rate_hz = 0.0;
  NavaidModel model = NavaidModel::kActual;
  ErrorModel errors = ErrorModel::kError;
  MlsStation station;
  double start_s = 0.0, end_s = kForever;
  double azimuth_limit_rad = 60.0 * std::numbers::pi / 180.0;  // |az| <= limit
  double elevation_min_rad = 1.0 * std::numbers::pi / 180.0;
  double elevation_max_rad = 20.0 * std::numbers::pi / 180.0;
  double max_range_m = 55600.0;  // 30 n.mi. (memo)
  double earth_radius_m = kEarthRadiusM;
  double azimuth_bias_sigma_rad = 0, azimuth_noise_sigma_rad = 0;
  double elevation_bias_sigma_rad = 0, elevation_noise_sigma_rad = 0;
};

struct MlsOutput {
  bool valid = false;
  double azimuth_rad = 0.0;    // conical azimuth, positive clockwise (right) of the centerline
  double elevation_rad = 0.0;  // conical elevation from the elevation antenna
  double range_m = 0.0;        // from the azimuth antenna (for information)
  double nominal_azimuth_rad = 0.0, nominal_elevation_rad = 0.0;  // model 2
  double last_valid_time_s = -1.0;
};
struct MlsState {
  std::uint64_t step = 0;
  double azimuth_bias_rad = 0, elevation_bias_rad = 0;
  double last_valid_time_s = -1.0;
};

// The MLS geometry: position in the (centerline, right, up) frame of the azimuth antenna.
struct MlsGeometry {
  Eigen::Vector3d local;  // forward, right, up, m
  double range_m, azimuth_rad, elevation_rad;
};
MlsGeometry MlsAngles(const MlsStation& st, const GeoPoint& antenna, const GeoPoint& aircraft, double re);

void Validate(const MlsConfig& c, std::string_view path);

class MlsModel {
 public:
  MlsModel(const MlsConfig& c, const RandomContext& rc);
  const MlsConfig& config() const { return c_; }
  MlsState InitialState() const;
  // Valid when start_s <= t <= end_s, the aircraft is ahead of the antenna (forward > 0),
  // |az| <= limit, el_min <= el <= el_max (angles before errors) and range <= max_range_m.
  MlsOutput Step(const NavaidInputs& in, double time_s, double dt_s, MlsState& s) const;

 private:
  MlsConfig c_;
  base::RandomStream bias_, az_noise_, el_noise_;
};

// ===================== Range difference (Loran / Omega, eqs. (7)-(9)) ============================
struct RdStation {
  GeoPoint position;   // height ignored: eq. (8) is a great-circle distance on the sphere
  GeoPoint estimated;  // model 2
};

struct RangeDifferenceConfig {
  bool enabled = true;
  double rate_hz = 0.0;
  NavaidModel model = NavaidModel::kActual;
  ErrorModel errors = ErrorModel::kError;
  RdStation master;
  std::array<RdStation, 2> slaves;
  double start_s = 0.0, end_s = kForever;
  // Transmission cycle: 0 = every call (Loran); > 0 (Omega: 10 s) = slave i's measurement is
  // refreshed once per cycle, at start_s + slave_lag_s[i] + k cycle_s, and held in between.
  double cycle_s = 0.0;
  std::array<double, 2> slave_lag_s{};
  double noise_sigma_m = 0.0;       // white random error, each measurement
  double correlated_sigma_m = 0.0;  // first-order Gauss-Markov error: stationary sigma
  double correlated_tau_s = 0.0;    // its time constant; white-noise strength Q = 2 sigma^2 / tau (eq. (9))
  double earth_radius_m = kEarthRadiusM;
};

struct RangeDifferenceOutput {
  std::array<bool, 2> valid{};
  std::array<bool, 2> updated{};                  // refreshed at this call
  std::array<double, 2> delta_range_m{};          // rho_master - rho_slave_i + errors (held between updates)
  std::array<double, 2> nominal_delta_range_m{};  // model 2
  std::array<double, 2> last_valid_time_s{-1.0, -1.0};
};
struct RangeDifferenceState {
  std::uint64_t step = 0;
  std::array<std::int64_t, 2> next_cycle{};  // Omega: next transmission number per slave
  std::array<bool, 2> have_correlated{};
  std::array<double, 2> correlated_m{};   // Gauss-Markov error at the last update
  std::array<double, 2> last_update_s{};  // time of the last update
  RangeDifferenceOutput held;             // measurement held between Omega updates
};

void Validate(const RangeDifferenceConfig& c, std::string_view path);

class RangeDifferenceModel {
 public:
  RangeDifferenceModel(const RangeDifferenceConfig& c, const RandomContext& rc);
  const RangeDifferenceConfig& config() const { return c_; }
  RangeDifferenceState InitialState() const { return {}; }
  // The correlated error is propagated exactly between updates (first-order Gauss-Markov):
  // x+ = phi x + sigma sqrt(1 - phi^2) N, phi = exp(-dt / tau), started at its stationary
  // distribution (x0 = sigma N), which is the discrete form of x' = -x / tau + w, Q = 2 sigma^2/tau.
  RangeDifferenceOutput Step(const NavaidInputs& in, double time_s, double dt_s, RangeDifferenceState& s) const;

 private:
  RangeDifferenceConfig c_;
  std::array<base::RandomStream, 2> noise_, corr_;
};

// One navaid module of a run, by name (its federate or its key in a navaid section). At most 9
// modules (memo).
inline constexpr std::size_t kMaxNavaidModules = 9;
struct NavaidModuleConfig {
  std::string name;
  std::variant<DmeConfig, MlsConfig, RangeDifferenceConfig> config;
};

}  // namespace avfed::models::navaid
