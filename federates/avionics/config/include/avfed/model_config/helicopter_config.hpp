// The helicopter's data files and scenario settings into the model's plain structs.
//
// Parameter file (models/helicopter/data/ch47b.toml): [vehicle], [actuators],
// [controls].stick_throw_*, [earth] and [stabder]; each entry { value, unit, confidence, source }.
// STABDER table (models/helicopter/data/stabder_table.toml, written by avfed-stabder):
// [header] airspeeds_kt, descent_rates_mps, parameter_hash; [raw] and [fit] one array of rows per
// item. Errors name the file, the line and the key.
#pragma once
#include <string>

#include "avfed/fedkit/scenario.hpp"
#include "avfed/models/helicopter/helicopter.hpp"

namespace avfed::model_config {

models::helicopter::HelicopterConfig ReadHelicopterParameters(const fedkit::Config& parameter_file);
models::helicopter::HelicopterConfig ReadHelicopterParameterFile(const std::string& path);

models::helicopter::StabderTable ReadStabderTable(const fedkit::Config& table_file);
models::helicopter::StabderTable ReadStabderTable(const std::string& path);

// The model from the two data files at their default rate (32 Hz) and options.
models::helicopter::HelicopterModel LoadHelicopterModel(const std::string& parameter_path,
                                                        const std::string& table_path);

// Scenario options of the helicopter federate: coupled (bool), table_method ("cubic_fit" |
// "raw_linear").
void ReadHelicopterOptions(const fedkit::Config& c, models::helicopter::HelicopterConfig& cfg);

// [initial]: the first waypoint and its desired velocity (latitude_deg, longitude_deg,
// altitude_down_m, groundspeed_mps, ground_track_deg, altitude_rate_up_mps), taken from
// `guidance`'s waypoints instead when [initial] has no latitude_deg and guidance has waypoints
// (track: the initial great-circle course to the second waypoint); then the three sets of initial
// errors (along_track_error_m, cross_track_error_m, altitude_error_m, groundspeed_error_mps,
// ground_track_error_deg, altitude_rate_error_mps, pitch_error_deg, bank_error_deg,
// heading_error_deg). Angles in degrees, all optional (default 0).
models::helicopter::InitialConditions ReadInitialConditions(const fedkit::Config& initial,
                                                            const fedkit::Config* guidance = nullptr);

}  // namespace avfed::model_config
