#include "avfed/models/navaid_toml.hpp"

#include <numbers>

#include "avfed/models/toml_config.hpp"

namespace avfed::models::navaid {

namespace {
constexpr double kDeg = std::numbers::pi / 180.0;

NavaidModel GetModel(const toml::table& t, std::string_view path) {
  const std::string m = cfg::GetString(t, path, "model", "actual");
  if (m == "actual") return NavaidModel::kActual;
  if (m == "with_nominal") return NavaidModel::kWithNominal;
  cfg::Fail(path, "model", "unknown model '" + m + "' (expected \"actual\" or \"with_nominal\")");
}

const toml::table& Required(const toml::table& t, std::string_view path, std::string_view key, std::string_view what) {
  const toml::node* n = t.get(key);
  if (n == nullptr) cfg::Fail(path, key, std::string(what));
  if (const toml::table* s = n->as_table()) return *s;
  cfg::Fail(path, key, "must be a table");
}

// lat_deg, lon_deg, alt_m and their est_* counterparts (which default to the actual values).
void GetPoints(const toml::table& t, std::string_view path, GeoPoint& actual, GeoPoint& est) {
  if (!t.contains("lat_deg") || !t.contains("lon_deg")) cfg::Fail(path, "lat_deg", "station coordinates lat_deg and lon_deg are required");
  actual.lat_rad = cfg::GetDouble(t, path, "lat_deg", 0) * kDeg;
  actual.lon_rad = cfg::GetDouble(t, path, "lon_deg", 0) * kDeg;
  actual.height_m = cfg::GetDouble(t, path, "alt_m", 0);
  est = actual;  // estimated coordinates default to the actual ones
  if (t.contains("est_lat_deg")) est.lat_rad = cfg::GetDouble(t, path, "est_lat_deg", 0) * kDeg;
  if (t.contains("est_lon_deg")) est.lon_rad = cfg::GetDouble(t, path, "est_lon_deg", 0) * kDeg;
  if (t.contains("est_alt_m")) est.height_m = cfg::GetDouble(t, path, "est_alt_m", 0);
}

void Common(const toml::table& t, std::string_view path, bool& enabled, double& rate_hz, NavaidModel& model) {
  enabled = cfg::GetBool(t, path, "enabled", true);
  rate_hz = cfg::GetNonNegative(t, path, "rate_hz", 0.0);
  model = GetModel(t, path);
}
}  // namespace

DmeConfig LoadDmeConfig(const toml::table& t, std::string_view path) {
  cfg::RejectUnknownKeys(t, path, {"enabled", "rate_hz", "model", "max_range_m", "earth_radius_m", "bias_sigma_m",
                                   "noise_sigma_m", "stations"});
  DmeConfig c;
  Common(t, path, c.enabled, c.rate_hz, c.model);
  c.max_range_m = cfg::GetNonNegative(t, path, "max_range_m", c.max_range_m);
  c.earth_radius_m = cfg::GetNonNegative(t, path, "earth_radius_m", c.earth_radius_m);
  const double bias = cfg::GetNonNegative(t, path, "bias_sigma_m", 0.0);
  const double noise = cfg::GetNonNegative(t, path, "noise_sigma_m", 0.0);
  const toml::node* sn = t.get("stations");
  if (sn == nullptr) cfg::Fail(path, "stations", "a DME navaid needs at least one station");
  const toml::array* arr = sn->as_array();
  if (arr == nullptr) cfg::Fail(path, "stations", "must be an array of tables");
  const std::string spath = cfg::Join(path, "stations");
  for (std::size_t i = 0; i < arr->size(); ++i) {
    const toml::table* st = arr->get(i)->as_table();
    const std::string p = spath + "[" + std::to_string(i) + "]";
    if (st == nullptr) cfg::Fail(spath, "", "element " + std::to_string(i) + " must be a table");
    cfg::RejectUnknownKeys(*st, p, {"name", "lat_deg", "lon_deg", "alt_m", "start_s", "end_s", "bias_sigma_m",
                                    "noise_sigma_m", "est_lat_deg", "est_lon_deg", "est_alt_m"});
    DmeStation s;
    s.name = cfg::GetString(*st, p, "name", "dme" + std::to_string(i));
    GetPoints(*st, p, s.position, s.estimated);
    s.start_s = cfg::GetDouble(*st, p, "start_s", 0.0);
    s.end_s = cfg::GetDouble(*st, p, "end_s", kForever);
    s.bias_sigma_m = cfg::GetNonNegative(*st, p, "bias_sigma_m", bias);
    s.noise_sigma_m = cfg::GetNonNegative(*st, p, "noise_sigma_m", noise);
    c.stations.push_back(s);
  }
  Validate(c, path);
  return c;
}

MlsConfig LoadMlsConfig(const toml::table& t, std::string_view path) {
  cfg::RejectUnknownKeys(t, path, {"enabled", "rate_hz", "model", "start_s", "end_s", "azimuth_limit_deg",
                                   "elevation_min_deg", "elevation_max_deg", "max_range_m", "earth_radius_m",
                                   "azimuth_bias_sigma_rad", "azimuth_noise_sigma_rad", "elevation_bias_sigma_rad",
                                   "elevation_noise_sigma_rad", "station"});
  MlsConfig c;
  Common(t, path, c.enabled, c.rate_hz, c.model);
  c.start_s = cfg::GetDouble(t, path, "start_s", 0.0);
  c.end_s = cfg::GetDouble(t, path, "end_s", kForever);
  c.azimuth_limit_rad = cfg::GetNonNegative(t, path, "azimuth_limit_deg", 60.0) * kDeg;
  c.elevation_min_rad = cfg::GetDouble(t, path, "elevation_min_deg", 1.0) * kDeg;
  c.elevation_max_rad = cfg::GetDouble(t, path, "elevation_max_deg", 20.0) * kDeg;
  c.max_range_m = cfg::GetNonNegative(t, path, "max_range_m", c.max_range_m);
  c.earth_radius_m = cfg::GetNonNegative(t, path, "earth_radius_m", c.earth_radius_m);
  c.azimuth_bias_sigma_rad = cfg::GetNonNegative(t, path, "azimuth_bias_sigma_rad", 0.0);
  c.azimuth_noise_sigma_rad = cfg::GetNonNegative(t, path, "azimuth_noise_sigma_rad", 0.0);
  c.elevation_bias_sigma_rad = cfg::GetNonNegative(t, path, "elevation_bias_sigma_rad", 0.0);
  c.elevation_noise_sigma_rad = cfg::GetNonNegative(t, path, "elevation_noise_sigma_rad", 0.0);
  const toml::table& st = Required(t, path, "station", "an MLS navaid needs its station table");
  const std::string p = cfg::Join(path, "station");
  cfg::RejectUnknownKeys(st, p, {"lat_deg", "lon_deg", "alt_m", "centerline_deg", "elevation_offset_m", "est_lat_deg",
                                 "est_lon_deg", "est_alt_m"});
  GetPoints(st, p, c.station.azimuth_antenna, c.station.estimated_azimuth_antenna);
  c.station.centerline_rad = cfg::GetDouble(st, p, "centerline_deg", 0.0) * kDeg;
  c.station.elevation_offset_m = cfg::GetVector<3>(st, p, "elevation_offset_m", {}, false);
  Validate(c, path);
  return c;
}

RangeDifferenceConfig LoadRangeDifferenceConfig(const toml::table& t, std::string_view path) {
  cfg::RejectUnknownKeys(t, path, {"enabled", "rate_hz", "model", "start_s", "end_s", "cycle_s", "slave_lag_s",
                                   "noise_sigma_m", "correlated_sigma_m", "correlated_tau_s", "earth_radius_m",
                                   "master", "slaves"});
  RangeDifferenceConfig c;
  Common(t, path, c.enabled, c.rate_hz, c.model);
  c.start_s = cfg::GetDouble(t, path, "start_s", 0.0);
  c.end_s = cfg::GetDouble(t, path, "end_s", kForever);
  c.cycle_s = cfg::GetNonNegative(t, path, "cycle_s", 0.0);
  c.slave_lag_s = cfg::GetVector<2>(t, path, "slave_lag_s", {}, true);
  c.noise_sigma_m = cfg::GetNonNegative(t, path, "noise_sigma_m", 0.0);
  c.correlated_sigma_m = cfg::GetNonNegative(t, path, "correlated_sigma_m", 0.0);
  c.correlated_tau_s = cfg::GetNonNegative(t, path, "correlated_tau_s", 0.0);
  c.earth_radius_m = cfg::GetNonNegative(t, path, "earth_radius_m", c.earth_radius_m);
  auto station = [&](const toml::table& st, const std::string& p, RdStation& out) {
    cfg::RejectUnknownKeys(st, p, {"name", "lat_deg", "lon_deg", "alt_m", "est_lat_deg", "est_lon_deg", "est_alt_m"});
    GetPoints(st, p, out.position, out.estimated);
  };
  station(Required(t, path, "master", "a range-difference navaid needs a master station"), cfg::Join(path, "master"),
          c.master);
  const toml::node* sn = t.get("slaves");
  const toml::array* arr = sn ? sn->as_array() : nullptr;
  if (arr == nullptr || arr->size() != 2) cfg::Fail(path, "slaves", "a range-difference navaid needs exactly two slave stations");
  for (std::size_t i = 0; i < 2; ++i) {
    const toml::table* st = arr->get(i)->as_table();
    const std::string p = cfg::Join(path, "slaves") + "[" + std::to_string(i) + "]";
    if (st == nullptr) cfg::Fail(p, "", "must be a table");
    station(*st, p, c.slaves[i]);
  }
  Validate(c, path);
  return c;
}

std::vector<NavaidModuleConfig> LoadNavaidModules(const toml::table& navaid, std::string_view path) {
  std::vector<NavaidModuleConfig> out;
  for (auto&& [key, node] : navaid) {
    const std::string name(key.str());
    const std::string p = cfg::Join(path, name);
    const toml::table* t = node.as_table();
    if (t == nullptr) cfg::Fail(path, name, "each navaid module must be a table");
    const std::string kind = cfg::GetString(*t, p, "kind", "");
    toml::table rest = *t;
    rest.erase("kind");
    if (kind == "dme") {
      out.push_back({name, LoadDmeConfig(rest, p)});
    } else if (kind == "mls") {
      out.push_back({name, LoadMlsConfig(rest, p)});
    } else if (kind == "range_difference") {
      out.push_back({name, LoadRangeDifferenceConfig(rest, p)});
    } else {
      cfg::Fail(p, "kind", "unknown navaid kind '" + kind + "' (expected \"dme\", \"mls\" or \"range_difference\")");
    }
  }
  if (out.size() > kMaxNavaidModules) {
    cfg::Fail(path, "", std::to_string(out.size()) + " navaid modules: at most 9");
  }
  return out;
}

}  // namespace avfed::models::navaid
