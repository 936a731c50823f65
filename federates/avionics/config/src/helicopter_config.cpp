#include "avfed/model_config/helicopter_config.hpp"

#include <cmath>

#include "avfed/model_config/common.hpp"

namespace avfed::model_config {

namespace mh = models::helicopter;

mh::HelicopterConfig ReadHelicopterParameters(const fedkit::Config& f) {
  mh::HelicopterConfig c;
  c.ixx = ParameterNumber(f, "vehicle.ixx");
  c.iyy = ParameterNumber(f, "vehicle.iyy");
  c.izz = ParameterNumber(f, "vehicle.izz");
  c.ixz = ParameterNumber(f, "vehicle.ixz");
  c.earth.gravity_mps2 = ParameterNumber(f, "vehicle.gravity");
  c.earth.radius_m = ParameterNumber(f, "earth.radius");
  auto& a = c.actuators;
  a.position_limit_m = ParameterNumber(f, "actuators.position_limit");
  a.rate_limit_mps = ParameterNumber(f, "actuators.rate_limit");
  a.boost_damping = ParameterNumber(f, "actuators.boost_damping");
  a.boost_natural_frequency = ParameterNumber(f, "actuators.boost_natural_frequency");
  a.flapping_damping = ParameterNumber(f, "actuators.flapping_damping");
  a.flapping_natural_frequency = ParameterNumber(f, "actuators.flapping_natural_frequency");
  // The gains map full actuator travel to full stick throw (memo, actuator and rotor section).
  const char* throws[4] = {"controls.stick_throw_longitudinal", "controls.stick_throw_collective",
                           "controls.stick_throw_lateral", "controls.stick_throw_directional"};
  for (int k = 0; k < 4; ++k) a.gain[k] = a.position_limit_m / ParameterNumber(f, throws[k]);
  c.airspeed_window_mps = ParameterNumber(f, "stabder.airspeed_window");
  c.descent_window_mps = ParameterNumber(f, "stabder.descent_window");
  c.operating_point_period_s = ParameterNumber(f, "stabder.update_period");
  return c;
}

mh::HelicopterConfig ReadHelicopterParameterFile(const std::string& path) {
  return ReadHelicopterParameters(fedkit::LoadConfigFile(path));
}

mh::StabderTable ReadStabderTable(const fedkit::Config& t) {
  const fedkit::Config header = t.Table("header");
  std::vector<double> airspeeds = header.Numbers("airspeeds_kt");
  std::vector<double> descents = header.Numbers("descent_rates_mps");
  const std::string hash = header.String("parameter_hash", "");
  const std::size_t nv = airspeeds.size(), nd = descents.size();
  if (nv < 4 || nd < 2) header.Fail("airspeeds_kt", "grid too small for a cubic fit (4 airspeeds, 2 descent rates)");
  const fedkit::Config raw_table = t.Table("raw"), fit_table = t.Table("fit");
  std::vector<double> raw(mh::kItemCount * nd * nv, 0.0), fit(mh::kItemCount * nd * 4, 0.0);
  for (int item = 0; item < mh::kItemCount; ++item) {
    const std::string name = mh::ItemName(item);
    const auto r = raw_table.NumberRows(name);
    const auto f = fit_table.NumberRows(name);
    if (r.size() != nd) raw_table.Fail(name, "needs one row per descent rate (" + std::to_string(nd) + ")");
    if (f.size() != nd) fit_table.Fail(name, "needs one row per descent rate (" + std::to_string(nd) + ")");
    for (std::size_t d = 0; d < nd; ++d) {
      if (r[d].size() != nv) raw_table.Fail(name, "row " + std::to_string(d) + " needs one value per airspeed");
      if (f[d].size() != 4) fit_table.Fail(name, "row " + std::to_string(d) + " needs 4 cubic coefficients");
      for (std::size_t v = 0; v < nv; ++v) raw[(item * nd + d) * nv + v] = r[d][v];
      for (int k = 0; k < 4; ++k) fit[(item * nd + d) * 4 + k] = f[d][k];
    }
  }
  // The table's descriptive keys (format, units, ...) are for its readers; claim them.
  for (const std::string& k : header.Keys()) header.Claim(k);
  return mh::StabderTable(std::move(airspeeds), std::move(descents), std::move(raw), std::move(fit), hash);
}

mh::StabderTable ReadStabderTable(const std::string& path) { return ReadStabderTable(fedkit::LoadConfigFile(path)); }

mh::HelicopterModel LoadHelicopterModel(const std::string& parameter_path, const std::string& table_path) {
  return mh::HelicopterModel(ReadHelicopterParameterFile(parameter_path), ReadStabderTable(table_path));
}

void ReadHelicopterOptions(const fedkit::Config& c, mh::HelicopterConfig& cfg) {
  cfg.coupled = c.Bool("coupled", cfg.coupled);
  const std::string method = c.String("table_method", "cubic_fit");
  if (method == "cubic_fit")
    cfg.table_method = mh::TableMethod::kCubicFit;
  else if (method == "raw_linear")
    cfg.table_method = mh::TableMethod::kRawLinear;
  else
    c.Fail("table_method", "must be \"cubic_fit\" (the memo's) or \"raw_linear\"");
}

mh::InitialConditions ReadInitialConditions(const fedkit::Config& c, const fedkit::Config* guidance) {
  constexpr double kDeg = 3.14159265358979323846 / 180.0;
  mh::InitialConditions ic;
  // Other federates' waypoints are read on a view of their own (see ConfigOfFederate).
  const std::vector<fedkit::Config> wps =
      guidance && guidance->IsArray("waypoints") ? guidance->Tables("waypoints") : std::vector<fedkit::Config>{};
  if (!c.Has("latitude_deg") && !wps.empty()) {
    const fedkit::Config& w1 = wps[0];
    ic.latitude = w1.Number("latitude_deg", 0.0) * kDeg;
    ic.longitude = w1.Number("longitude_deg", 0.0) * kDeg;
    ic.altitude_down = w1.Number("altitude_m", 0.0);
    ic.groundspeed = w1.Number("velocity_mps", 0.0);
    ic.altitude_rate_up = -w1.Number("descent_rate_mps", 0.0);
    if (wps.size() > 1) {
      const double l2 = wps[1].Number("latitude_deg", 0.0) * kDeg,
                   dl = wps[1].Number("longitude_deg", 0.0) * kDeg - ic.longitude;
      ic.ground_track =
          std::atan2(std::sin(dl) * std::cos(l2),
                     std::cos(ic.latitude) * std::sin(l2) - std::sin(ic.latitude) * std::cos(l2) * std::cos(dl));
    }
  } else {
    ic.latitude = c.Number("latitude_deg", 0.0) * kDeg;
    ic.longitude = c.Number("longitude_deg", 0.0) * kDeg;
    ic.altitude_down = c.Number("altitude_down_m", 0.0);
    ic.groundspeed = c.Number("groundspeed_mps", 0.0);
    ic.ground_track = c.Number("ground_track_deg", 0.0) * kDeg;
    ic.altitude_rate_up = c.Number("altitude_rate_up_mps", 0.0);
  }
  ic.along_track_error = c.Number("along_track_error_m", 0.0);
  ic.cross_track_error = c.Number("cross_track_error_m", 0.0);
  ic.altitude_error = c.Number("altitude_error_m", 0.0);
  ic.groundspeed_error = c.Number("groundspeed_error_mps", 0.0);
  ic.ground_track_error = c.Number("ground_track_error_deg", 0.0) * kDeg;
  ic.altitude_rate_error = c.Number("altitude_rate_error_mps", 0.0);
  ic.pitch_error = c.Number("pitch_error_deg", 0.0) * kDeg;
  ic.bank_error = c.Number("bank_error_deg", 0.0) * kDeg;
  ic.heading_error = c.Number("heading_error_deg", 0.0) * kDeg;
  return ic;
}

}  // namespace avfed::model_config
