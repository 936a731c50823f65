#include "avfed/models/navaid.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

namespace avfed::models::navaid {

GeoPoint Aircraft(const NavaidInputs& in) { return {in.lat_rad, in.lon_rad, -in.z_m}; }
GeoPoint DesiredAircraft(const NavaidInputs& in) { return {in.desired_lat_rad, in.desired_lon_rad, -in.desired_z_m}; }

namespace {
[[noreturn]] void Fail(std::string_view path, std::string_view key, const std::string& msg) {
  throw ConfigError(std::string(path) + "." + std::string(key) + ": " + msg);
}
void NonNegative(double v, std::string_view path, std::string_view key) {
  if (!(v >= 0.0)) {
    std::ostringstream os;
    os << "must be >= 0 (got " << v << ")";
    Fail(path, key, os.str());
  }
}
void CheckPoint(const GeoPoint& p, std::string_view path, std::string_view key) {
  if (!(std::abs(p.lat_rad) <= 0.5 * std::numbers::pi)) Fail(path, key, "latitude outside [-90, 90] deg");
  if (!std::isfinite(p.lon_rad) || !std::isfinite(p.height_m)) Fail(path, key, "coordinates must be finite");
}
void CheckWindow(double start, double end, std::string_view path, std::string_view key) {
  if (!(start <= end)) Fail(path, key, "start_s must not exceed end_s");
}
// Error term: zero sigma leaves it out (exact output).
double Err(ErrorModel m, double sigma, double n) { return m == ErrorModel::kError && sigma != 0.0 ? sigma * n : 0.0; }
}  // namespace

// ---------------------------------------------------------------------------------------- DME
void Validate(const DmeConfig& c, std::string_view path) {
  if (c.stations.empty()) Fail(path, "stations", "a DME navaid needs at least one station");
  if (c.stations.size() > kDmeMaxStations) {
    Fail(path, "stations", std::to_string(c.stations.size()) + " stations: at most 10 per run");
  }
  NonNegative(c.max_range_m, path, "max_range_m");
  if (!(c.earth_radius_m > 0.0)) Fail(path, "earth_radius_m", "must be > 0");
  for (std::size_t i = 0; i < c.stations.size(); ++i) {
    const auto& s = c.stations[i];
    const std::string key = "stations[" + std::to_string(i) + "]";
    CheckPoint(s.position, path, key);
    CheckPoint(s.estimated, path, key);
    CheckWindow(s.start_s, s.end_s, path, key);
    NonNegative(s.bias_sigma_m, path, key + ".bias_sigma_m");
    NonNegative(s.noise_sigma_m, path, key + ".noise_sigma_m");
  }
  // At most three at once: the overlap count is largest at some station's start time.
  for (const auto& a : c.stations) {
    std::size_t n = 0;
    for (const auto& b : c.stations) n += (b.start_s <= a.start_s && a.start_s <= b.end_s) ? 1 : 0;
    if (n > kDmeChannels) {
      std::ostringstream os;
      os << n << " stations scheduled at once at t = " << a.start_s << " s: at most 3 (set start_s/end_s)";
      Fail(path, "stations", os.str());
    }
  }
}

DmeModel::DmeModel(const DmeConfig& c, const RandomContext& rc) : c_(c), bias_(rc.seed, rc.federate, "dme.bias") {
  Validate(c_, "navaid.dme");
  for (std::size_t i = 0; i < c_.stations.size(); ++i) {
    noise_.emplace_back(rc.seed, rc.federate, "dme.noise." + std::to_string(i));
  }
}

DmeState DmeModel::InitialState() const {
  DmeState s;
  s.last_valid_time_s.fill(-1.0);
  for (std::size_t i = 0; i < c_.stations.size(); ++i) {
    s.bias_m[i] = Err(c_.errors, c_.stations[i].bias_sigma_m, bias_.Gaussian(i));
  }
  return s;
}

DmeOutput DmeModel::Step(const NavaidInputs& in, double t, double, DmeState& s) const {
  DmeOutput out;
  const GeoPoint ac = Aircraft(in);
  std::size_t ch = 0;
  for (std::size_t i = 0; i < c_.stations.size() && ch < kDmeChannels; ++i) {
    const DmeStation& st = c_.stations[i];
    if (!(st.start_s <= t && t <= st.end_s)) continue;
    DmeChannel& o = out.channels[ch++];
    o.station_index = static_cast<int>(i);
    // Slant range between the station and the aircraft over the spherical Earth (the exact
    // form of memo eq. (4), which the memo notes is an approximation high by ~0.15 % at 370 km).
    const double r = SlantRange(st.position, ac, c_.earth_radius_m);
    o.valid = r <= c_.max_range_m && LineOfSight(st.position, ac, c_.earth_radius_m);
    if (o.valid) {
      o.range_m = r + s.bias_m[i] + Err(c_.errors, st.noise_sigma_m, noise_[i].Gaussian(s.step));
      s.last_valid_time_s[i] = t;
    }
    o.last_valid_time_s = s.last_valid_time_s[i];
    if (c_.model == NavaidModel::kWithNominal) {
      o.nominal_range_m = SlantRange(st.estimated, DesiredAircraft(in), c_.earth_radius_m);
    }
  }
  ++s.step;
  return out;
}

// ---------------------------------------------------------------------------------------- MLS
MlsGeometry MlsAngles(const MlsStation& st, const GeoPoint& antenna, const GeoPoint& aircraft, double re) {
  // Local (north, east, up) at the azimuth antenna, rotated to (centerline, right, up).
  const Eigen::Vector3d d = LocalNorthEastUp(antenna) * (ToCartesian(aircraft, re) - ToCartesian(antenna, re));
  const double c = std::cos(st.centerline_rad), s = std::sin(st.centerline_rad);
  const Eigen::Vector3d l(c * d.x() + s * d.y(), -s * d.x() + c * d.y(), d.z());
  MlsGeometry g;
  g.local = l;
  g.range_m = l.norm();
  // Conical azimuth (eq. (6)): angle between the line of sight and the vertical plane of the
  // centerline, asin(right / R).
  g.azimuth_rad = std::asin(l.y() / g.range_m);
  // Conical elevation (eq. (5)): angle above the horizontal plane seen from the elevation antenna;
  // subtracting the antenna's offset is the memo's correction for the frame's origin at the
  // azimuth antenna.
  const Eigen::Vector3d e =
      l - Eigen::Vector3d(st.elevation_offset_m[0], st.elevation_offset_m[1], st.elevation_offset_m[2]);
  g.elevation_rad = std::asin(e.z() / e.norm());
  return g;
}

void Validate(const MlsConfig& c, std::string_view path) {
  CheckPoint(c.station.azimuth_antenna, path, "station");
  CheckPoint(c.station.estimated_azimuth_antenna, path, "station");
  CheckWindow(c.start_s, c.end_s, path, "start_s");
  NonNegative(c.max_range_m, path, "max_range_m");
  NonNegative(c.azimuth_limit_rad, path, "azimuth_limit_deg");
  if (!(c.elevation_min_rad <= c.elevation_max_rad))
    Fail(path, "elevation_min_deg", "must not exceed elevation_max_deg");
  NonNegative(c.azimuth_bias_sigma_rad, path, "azimuth_bias_sigma_rad");
  NonNegative(c.azimuth_noise_sigma_rad, path, "azimuth_noise_sigma_rad");
  NonNegative(c.elevation_bias_sigma_rad, path, "elevation_bias_sigma_rad");
  NonNegative(c.elevation_noise_sigma_rad, path, "elevation_noise_sigma_rad");
}

MlsModel::MlsModel(const MlsConfig& c, const RandomContext& rc)
    : c_(c),
      bias_(rc.seed, rc.federate, "mls.bias"),
      az_noise_(rc.seed, rc.federate, "mls.noise.azimuth"),
      el_noise_(rc.seed, rc.federate, "mls.noise.elevation") {
  Validate(c_, "navaid.mls");
}

MlsState MlsModel::InitialState() const {
  MlsState s;
  s.azimuth_bias_rad = Err(c_.errors, c_.azimuth_bias_sigma_rad, bias_.Gaussian(0));
  s.elevation_bias_rad = Err(c_.errors, c_.elevation_bias_sigma_rad, bias_.Gaussian(1));
  return s;
}

MlsOutput MlsModel::Step(const NavaidInputs& in, double t, double, MlsState& s) const {
  MlsOutput o;
  const MlsGeometry g = MlsAngles(c_.station, c_.station.azimuth_antenna, Aircraft(in), c_.earth_radius_m);
  o.valid = c_.start_s <= t && t <= c_.end_s && g.local.x() > 0.0 && std::abs(g.azimuth_rad) <= c_.azimuth_limit_rad &&
            g.elevation_rad >= c_.elevation_min_rad && g.elevation_rad <= c_.elevation_max_rad &&
            g.range_m <= c_.max_range_m;
  if (o.valid) {
    o.azimuth_rad =
        g.azimuth_rad + s.azimuth_bias_rad + Err(c_.errors, c_.azimuth_noise_sigma_rad, az_noise_.Gaussian(s.step));
    o.elevation_rad = g.elevation_rad + s.elevation_bias_rad +
                      Err(c_.errors, c_.elevation_noise_sigma_rad, el_noise_.Gaussian(s.step));
    o.range_m = g.range_m;
    s.last_valid_time_s = t;
  }
  o.last_valid_time_s = s.last_valid_time_s;
  if (c_.model == NavaidModel::kWithNominal) {
    const MlsGeometry n =
        MlsAngles(c_.station, c_.station.estimated_azimuth_antenna, DesiredAircraft(in), c_.earth_radius_m);
    o.nominal_azimuth_rad = n.azimuth_rad;
    o.nominal_elevation_rad = n.elevation_rad;
  }
  ++s.step;
  return o;
}

// ------------------------------------------------------------------------- range difference
void Validate(const RangeDifferenceConfig& c, std::string_view path) {
  CheckPoint(c.master.position, path, "master");
  CheckPoint(c.master.estimated, path, "master");
  for (int i = 0; i < 2; ++i) {
    CheckPoint(c.slaves[i].position, path, "slaves[" + std::to_string(i) + "]");
    CheckPoint(c.slaves[i].estimated, path, "slaves[" + std::to_string(i) + "]");
    NonNegative(c.slave_lag_s[i], path, "slave_lag_s");
    if (c.cycle_s > 0.0 && !(c.slave_lag_s[i] < c.cycle_s)) Fail(path, "slave_lag_s", "each lag must be < cycle_s");
  }
  CheckWindow(c.start_s, c.end_s, path, "start_s");
  NonNegative(c.cycle_s, path, "cycle_s");
  NonNegative(c.noise_sigma_m, path, "noise_sigma_m");
  NonNegative(c.correlated_sigma_m, path, "correlated_sigma_m");
  NonNegative(c.correlated_tau_s, path, "correlated_tau_s");
  if (c.correlated_sigma_m > 0.0 && !(c.correlated_tau_s > 0.0)) {
    Fail(path, "correlated_tau_s", "must be > 0 when correlated_sigma_m > 0");
  }
}

RangeDifferenceModel::RangeDifferenceModel(const RangeDifferenceConfig& c, const RandomContext& rc)
    : c_(c),
      noise_{base::RandomStream(rc.seed, rc.federate, "range_difference.noise.0"),
             base::RandomStream(rc.seed, rc.federate, "range_difference.noise.1")},
      corr_{base::RandomStream(rc.seed, rc.federate, "range_difference.correlated.0"),
            base::RandomStream(rc.seed, rc.federate, "range_difference.correlated.1")} {
  Validate(c_, "navaid.range_difference");
}

RangeDifferenceOutput RangeDifferenceModel::Step(const NavaidInputs& in, double t, double,
                                                 RangeDifferenceState& s) const {
  RangeDifferenceOutput& o = s.held;
  o.updated = {false, false};
  const bool active = c_.start_s <= t && t <= c_.end_s;
  const double re = c_.earth_radius_m;
  const GeoPoint ac = Aircraft(in);
  for (int i = 0; i < 2; ++i) {
    if (!active) {
      o.valid[i] = false;
      o.delta_range_m[i] = 0.0;
      continue;
    }
    bool update = true;
    if (c_.cycle_s > 0.0) {
      // Omega: slave i transmits at start + lag_i + k cycle; refresh once per transmission.
      const double since = t - c_.start_s - c_.slave_lag_s[i];
      const auto k = since >= 0.0 ? static_cast<std::int64_t>(std::floor(since / c_.cycle_s)) : -1;
      update = k >= s.next_cycle[i];
      if (update) s.next_cycle[i] = k + 1;
    }
    if (!update) continue;  // hold the last measurement (valid stays as it was)
    // TM X-3491 eqs. (7)-(8): range difference of great-circle distances master - slave.
    const double rho_m = GreatCircleDistance(c_.master.position, ac, re);
    const double rho_s = GreatCircleDistance(c_.slaves[i].position, ac, re);
    double e = 0.0;
    if (c_.errors == ErrorModel::kError) {
      if (c_.correlated_sigma_m != 0.0) {
        const double n = corr_[i].Gaussian(s.step);
        if (!s.have_correlated[i]) {
          s.correlated_m[i] = c_.correlated_sigma_m * n;  // stationary start
          s.have_correlated[i] = true;
        } else {
          const double phi = std::exp(-(t - s.last_update_s[i]) / c_.correlated_tau_s);
          s.correlated_m[i] = phi * s.correlated_m[i] + c_.correlated_sigma_m * std::sqrt(1.0 - phi * phi) * n;
        }
        e += s.correlated_m[i];
      }
      if (c_.noise_sigma_m != 0.0) e += c_.noise_sigma_m * noise_[i].Gaussian(s.step);
    }
    s.last_update_s[i] = t;
    o.delta_range_m[i] = e == 0.0 ? rho_m - rho_s : rho_m - rho_s + e;
    o.valid[i] = true;
    o.updated[i] = true;
    o.last_valid_time_s[i] = t;
    if (c_.model == NavaidModel::kWithNominal) {
      const GeoPoint d = DesiredAircraft(in);
      o.nominal_delta_range_m[i] =
          GreatCircleDistance(c_.master.estimated, d, re) - GreatCircleDistance(c_.slaves[i].estimated, d, re);
    }
  }
  ++s.step;
  return o;
}

}  // namespace avfed::models::navaid
