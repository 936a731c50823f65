// The navaids' config. Angles of coordinates and limits in degrees (keys *_deg), everything else
// SI. Bad input is an error naming the key (e.g. "federates.dme.config.stations").
//
// DME table:  enabled, rate_hz, model = "actual" (model 1, default) | "with_nominal" (model 2),
//   max_range_m (370000), earth_radius_m (6378163.1), bias_sigma_m, noise_sigma_m (defaults for
//   every station), stations = [ { name, lat_deg, lon_deg, alt_m (up), start_s (0), end_s (inf),
//   bias_sigma_m, noise_sigma_m, est_lat_deg, est_lon_deg, est_alt_m (default: actual) }, ... ]
//   (1 to 10 stations, at most 3 with overlapping windows).
// MLS table:  enabled, rate_hz, model, start_s, end_s, azimuth_limit_deg (60), elevation_min_deg
//   (1), elevation_max_deg (20), max_range_m (55600), earth_radius_m, azimuth_bias_sigma_rad,
//   azimuth_noise_sigma_rad, elevation_bias_sigma_rad, elevation_noise_sigma_rad,
//   station = { lat_deg, lon_deg, alt_m, centerline_deg, elevation_offset_m = [fwd, right, up],
//               est_lat_deg, est_lon_deg, est_alt_m }   (required)
// Range-difference table: enabled, rate_hz, model, start_s, end_s, cycle_s (0 = Loran, 10 =
//   Omega), slave_lag_s = [a, b], noise_sigma_m, correlated_sigma_m, correlated_tau_s,
//   earth_radius_m, master = { name, lat_deg, lon_deg, alt_m, est_lat_deg, est_lon_deg, est_alt_m }
//   (required), slaves = [ {...}, {...} ] (exactly two, same keys).
#pragma once
#include <vector>

#include "avfed/fedkit/scenario.hpp"
#include "avfed/models/navaid.hpp"

namespace avfed::model_config {

models::navaid::DmeConfig ReadDmeConfig(const fedkit::Config& c);
models::navaid::MlsConfig ReadMlsConfig(const fedkit::Config& c);
models::navaid::RangeDifferenceConfig ReadRangeDifferenceConfig(const fedkit::Config& c);

// A whole navaid section: every sub-table is one navaid module (its key is the module name) with
// kind = "dme" | "mls" | "range_difference" and that kind's keys. At most 9 modules (memo).
std::vector<models::navaid::NavaidModuleConfig> ReadNavaidModules(const fedkit::Config& navaid);

}  // namespace avfed::model_config
