#include "avfed/model_config/navaid_config.hpp"

#include <numbers>

#include "avfed/model_config/common.hpp"

namespace avfed::model_config {

namespace nv = models::navaid;

namespace {
constexpr double kDeg = std::numbers::pi / 180.0;

nv::NavaidModel ModelOf(const fedkit::Config& c) {
  const std::string m = c.String("model", "actual");
  if (m == "actual") return nv::NavaidModel::kActual;
  if (m == "with_nominal") return nv::NavaidModel::kWithNominal;
  c.Fail("model", "unknown model '" + m + "' (expected \"actual\" or \"with_nominal\")");
}

fedkit::Config Required(const fedkit::Config& c, const std::string& key, const std::string& what) {
  if (!c.Has(key)) c.Fail(key, what);
  return c.Table(key);
}

// lat_deg, lon_deg, alt_m and their est_* counterparts (which default to the actual values).
void Points(const fedkit::Config& c, nv::GeoPoint& actual, nv::GeoPoint& est) {
  if (!c.Has("lat_deg") || !c.Has("lon_deg")) c.Fail("lat_deg", "station coordinates lat_deg and lon_deg are required");
  actual.lat_rad = c.Number("lat_deg") * kDeg;
  actual.lon_rad = c.Number("lon_deg") * kDeg;
  actual.height_m = c.Number("alt_m", 0.0);
  est.lat_rad = c.Has("est_lat_deg") ? c.Number("est_lat_deg") * kDeg : actual.lat_rad;
  est.lon_rad = c.Has("est_lon_deg") ? c.Number("est_lon_deg") * kDeg : actual.lon_rad;
  est.height_m = c.Number("est_alt_m", actual.height_m);
}

void Common(const fedkit::Config& c, bool& enabled, double& rate_hz, nv::NavaidModel& model) {
  enabled = c.Bool("enabled", true);
  rate_hz = NonNegative(c, "rate_hz", 0.0);
  model = ModelOf(c);
}
}  // namespace

nv::DmeConfig ReadDmeConfig(const fedkit::Config& c) {
  nv::DmeConfig out;
  Common(c, out.enabled, out.rate_hz, out.model);
  out.max_range_m = NonNegative(c, "max_range_m", out.max_range_m);
  out.earth_radius_m = NonNegative(c, "earth_radius_m", out.earth_radius_m);
  const double bias = NonNegative(c, "bias_sigma_m", 0.0);
  const double noise = NonNegative(c, "noise_sigma_m", 0.0);
  if (!c.Has("stations")) c.Fail("stations", "a DME navaid needs at least one station");
  std::size_t i = 0;
  for (const fedkit::Config& st : c.Tables("stations")) {
    nv::DmeStation s;
    s.name = st.String("name", "dme" + std::to_string(i++));
    Points(st, s.position, s.estimated);
    s.start_s = st.Number("start_s", 0.0);
    s.end_s = st.Number("end_s", nv::kForever);
    s.bias_sigma_m = NonNegative(st, "bias_sigma_m", bias);
    s.noise_sigma_m = NonNegative(st, "noise_sigma_m", noise);
    out.stations.push_back(s);
  }
  CheckedBy(c, [&] { nv::Validate(out, c.path()); });
  return out;
}

nv::MlsConfig ReadMlsConfig(const fedkit::Config& c) {
  nv::MlsConfig out;
  Common(c, out.enabled, out.rate_hz, out.model);
  out.start_s = c.Number("start_s", 0.0);
  out.end_s = c.Number("end_s", nv::kForever);
  out.azimuth_limit_rad = NonNegative(c, "azimuth_limit_deg", 60.0) * kDeg;
  out.elevation_min_rad = c.Number("elevation_min_deg", 1.0) * kDeg;
  out.elevation_max_rad = c.Number("elevation_max_deg", 20.0) * kDeg;
  out.max_range_m = NonNegative(c, "max_range_m", out.max_range_m);
  out.earth_radius_m = NonNegative(c, "earth_radius_m", out.earth_radius_m);
  out.azimuth_bias_sigma_rad = NonNegative(c, "azimuth_bias_sigma_rad", 0.0);
  out.azimuth_noise_sigma_rad = NonNegative(c, "azimuth_noise_sigma_rad", 0.0);
  out.elevation_bias_sigma_rad = NonNegative(c, "elevation_bias_sigma_rad", 0.0);
  out.elevation_noise_sigma_rad = NonNegative(c, "elevation_noise_sigma_rad", 0.0);
  const fedkit::Config st = Required(c, "station", "an MLS navaid needs its station table");
  Points(st, out.station.azimuth_antenna, out.station.estimated_azimuth_antenna);
  out.station.centerline_rad = st.Number("centerline_deg", 0.0) * kDeg;
  out.station.elevation_offset_m = Channels<3>(st, "elevation_offset_m", {}, false);
  CheckedBy(c, [&] { nv::Validate(out, c.path()); });
  return out;
}

nv::RangeDifferenceConfig ReadRangeDifferenceConfig(const fedkit::Config& c) {
  nv::RangeDifferenceConfig out;
  Common(c, out.enabled, out.rate_hz, out.model);
  out.start_s = c.Number("start_s", 0.0);
  out.end_s = c.Number("end_s", nv::kForever);
  out.cycle_s = NonNegative(c, "cycle_s", 0.0);
  out.slave_lag_s = Channels<2>(c, "slave_lag_s", {}, true);
  out.noise_sigma_m = NonNegative(c, "noise_sigma_m", 0.0);
  out.correlated_sigma_m = NonNegative(c, "correlated_sigma_m", 0.0);
  out.correlated_tau_s = NonNegative(c, "correlated_tau_s", 0.0);
  out.earth_radius_m = NonNegative(c, "earth_radius_m", out.earth_radius_m);
  auto station = [](const fedkit::Config& st, nv::RdStation& s) {
    st.Claim("name");  // a label for the reader of the scenario
    Points(st, s.position, s.estimated);
  };
  station(Required(c, "master", "a range-difference navaid needs a master station"), out.master);
  const std::vector<fedkit::Config> slaves =
      c.Has("slaves") && c.IsArray("slaves") ? c.Tables("slaves") : std::vector<fedkit::Config>{};
  if (slaves.size() != 2) c.Fail("slaves", "a range-difference navaid needs exactly two slave stations");
  for (std::size_t i = 0; i < 2; ++i) station(slaves[i], out.slaves[i]);
  CheckedBy(c, [&] { nv::Validate(out, c.path()); });
  return out;
}

std::vector<nv::NavaidModuleConfig> ReadNavaidModules(const fedkit::Config& navaid) {
  std::vector<nv::NavaidModuleConfig> out;
  for (const std::string& name : navaid.Keys()) {
    if (!navaid.IsTable(name)) navaid.Fail(name, "each navaid module must be a table");
    const fedkit::Config t = navaid.Table(name);
    const std::string kind = t.String("kind", "");
    if (kind == "dme") {
      out.push_back({name, ReadDmeConfig(t)});
    } else if (kind == "mls") {
      out.push_back({name, ReadMlsConfig(t)});
    } else if (kind == "range_difference") {
      out.push_back({name, ReadRangeDifferenceConfig(t)});
    } else {
      t.Fail("kind", "unknown navaid kind '" + kind + "' (expected \"dme\", \"mls\" or \"range_difference\")");
    }
  }
  if (out.size() > nv::kMaxNavaidModules) navaid.Fail("", std::to_string(out.size()) + " navaid modules: at most 9");
  return out;
}

}  // namespace avfed::model_config
