// Helicopter (TM X-3491 "Aircraft simulation model") and winds federates.
#include <cmath>
#include <limits>

#include <toml++/toml.h>

#include "avfed/avionics/plant.hpp"
#include "avfed/fedkit/plugins.hpp"
#include "avfed/models/helicopter/messages.hpp"
#include "avfed/models/helicopter/params.hpp"

namespace avfed::avionics {

namespace heli = avfed::models::helicopter;
namespace winds = avfed::models::winds;
using fedkit::Context;
using fedkit::StepInfo;
using fedkit::Timing;

namespace {

constexpr double kDeg = 3.14159265358979323846 / 180.0;

// Memo "Helicopter initialization": the first waypoint and its desired velocity, taken from the
// guidance federate's waypoints (track: the initial great-circle course to the second waypoint)
// unless [initial] gives the position itself; then the three sets of initial errors.
heli::InitialConditions ReadInitial(const Context& ctx) {
  const fedkit::Config c = ctx.config().Table("initial");
  heli::InitialConditions ic;
  const std::string guidance = ctx.config().String("guidance", "guidance");
  const fedkit::FederateSpec* g = ctx.scenario().Find(guidance);
  const toml::array* wps = g ? g->config->Raw().get_as<toml::array>("waypoints") : nullptr;
  if (!c.Has("latitude_deg") && wps && !wps->empty()) {
    auto num = [&](const toml::table* t, const char* k, double d) { return t ? t->get(k) ? t->get(k)->value_or(d) : d : d; };
    const toml::table* w1 = (*wps)[0].as_table();
    const toml::table* w2 = wps->size() > 1 ? (*wps)[1].as_table() : nullptr;
    ic.latitude = num(w1, "latitude_deg", 0) * kDeg;
    ic.longitude = num(w1, "longitude_deg", 0) * kDeg;
    ic.altitude_down = num(w1, "altitude_m", 0);
    ic.groundspeed = num(w1, "velocity_mps", 0);
    ic.altitude_rate_up = -num(w1, "descent_rate_mps", 0);
    if (w2) {
      const double l2 = num(w2, "latitude_deg", 0) * kDeg, dl = num(w2, "longitude_deg", 0) * kDeg - ic.longitude;
      ic.ground_track = std::atan2(std::sin(dl) * std::cos(l2),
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

heli::HelicopterModel LoadModel(const Context& ctx) {
  const auto& c = ctx.config();
  // Defaults: the installation's data files (share/avfed/helicopter).
  const std::string params = c.Has("parameters") ? c.Path("parameters") : fedkit::DataFile("helicopter/ch47b.toml");
  const std::string table = c.Has("table") ? c.Path("table") : fedkit::DataFile("helicopter/stabder_table.toml");
  auto cfg = heli::HelicopterConfig::FromParameters(heli::ParameterFile::Load(params));
  cfg.rate_hz = ctx.rate().ToDouble();
  cfg.coupled = c.Bool("coupled", false);
  const std::string method = c.String("table_method", "cubic_fit");
  if (method == "cubic_fit")
    cfg.table_method = heli::TableMethod::kCubicFit;
  else if (method == "raw_linear")
    cfg.table_method = heli::TableMethod::kRawLinear;
  else
    c.Fail("table_method", "must be \"cubic_fit\" (the memo's) or \"raw_linear\"");
  return heli::HelicopterModel(cfg, heli::StabderTable::Load(table));
}

}  // namespace

Helicopter::Helicopter(Context& ctx)
    : name_(ctx.name()),
      model_(LoadModel(ctx)),
      initial_(ReadInitial(ctx)),
      sticks_(ctx.In<msg::StickCommand>(ctx.config().String("stick_topic", "control_sticks"), Timing::kPreviousInstant)),
      guidance_(ctx.In<msg::GuidanceCommand>(ctx.config().String("guidance_topic", "guidance"), Timing::kPreviousInstant)),
      wind_(ctx.In<msg::WindOutput>(ctx.config().String("wind_topic", "wind"))),
      out_(ctx.Out<msg::HelicopterOutput>(ctx.config().String("topic", "helicopter"))) {}

void Helicopter::Step(const StepInfo& s) {
  heli::HelicopterInputs in;
  if (const auto* w = wind_.Get()) in.wind_ned = Eigen::Vector3d(w->wind_ned_mps[0], w->wind_ned_mps[1], w->wind_ned_mps[2]);
  try {
    heli::HelicopterOutputs y;
    if (s.step == 0) {
      state_ = model_.Initialize(initial_, in.wind_ned, s.time_s);
      y = model_.Observe(state_, in, s.time_s);
    } else {
      // The sticks held over the last frame (the control computer merges the pilot's inputs).
      if (const auto* cmd = sticks_.Get()) heli::FromMessage(*cmd, in);
      // STABDER's operating point follows the commanded airspeed and descent rate (memo).
      if (const auto* g = guidance_.Get()) {
        in.commanded_airspeed_mps = g->airspeed_mps;
        in.commanded_descent_rate_mps = -g->climb_rate_mps;
      }
      y = model_.Step(in, s.time_s - s.dt_s, s.dt_s, state_);
    }
    msg::HelicopterOutput m{};
    heli::ToMessage(y, m);
    out_.Write(m);
  } catch (const heli::NonFiniteStateError& e) {
    throw std::runtime_error("federate '" + name_ + "' at instant " + std::to_string(s.instant) + ": " + e.what());
  }
}

Winds::Winds(Context& ctx)
    : heli_(ctx.In<msg::HelicopterOutput>(ctx.config().String("helicopter_topic", "helicopter"), Timing::kPreviousInstant)),
      out_(ctx.Out<msg::WindOutput>(ctx.config().String("topic", "wind"))),
      initial_altitude_down_m_(ctx.config().Number("initial_altitude_down_m", 0.0)) {
  const auto& c = ctx.config();
  winds::WindConfig w;
  w.model = static_cast<int>(c.Integer("model", 1));
  if (w.model < 1 || w.model > 3) c.Fail("model", "must be 1 (zero), 2 (constant or shear) or 3 (with correlated winds and gusts)");
  const auto heights = c.Numbers("shear_heights_m", std::vector<double>{});
  const auto speeds = c.Numbers("shear_speeds_mps", std::vector<double>{});
  const auto dirs = c.Numbers("shear_directions_deg", std::vector<double>{});
  if (heights.size() != speeds.size() || heights.size() != dirs.size())
    c.Fail("shear_heights_m", "shear_heights_m, shear_speeds_mps and shear_directions_deg need the same length");
  if (heights.size() > 4) c.Fail("shear_heights_m", "at most 4 shear points (memo)");
  for (std::size_t i = 0; i < heights.size(); ++i) w.shear.push_back({heights[i], speeds[i], dirs[i] * kDeg});
  w.horizontal_speed = {c.Number("sigma_speed_mps", 0.0), c.Number("correlation_distance_speed_m", 533.4)};
  w.horizontal_direction = {c.Number("sigma_direction_deg", 0.0) * kDeg, c.Number("correlation_distance_direction_m", 533.4)};
  w.vertical_speed = {c.Number("sigma_vertical_mps", 0.0), c.Number("correlation_distance_vertical_m", 152.4)};
  w.gust_sigma_horizontal = c.Number("gust_sigma_horizontal_mps", 0.0);
  w.gust_sigma_vertical = c.Number("gust_sigma_vertical_mps", 0.0);
  w.seed = ctx.seed();
  w.federate_name = ctx.name();
  try {
    w.Validate();
  } catch (const std::exception& e) {
    c.Fail("", e.what());
  }
  model_ = winds::WindModel(w);
  model_id_ = w.model;
  // The memo runs the winds at the helicopter's rate, not adjustable.
  const std::string heli_name = c.String("helicopter", "helicopter");
  if (const auto* h = ctx.scenario().Find(heli_name); h && h->rate != ctx.rate())
    throw fedkit::ScenarioError(ctx.scenario().file + ": federate '" + ctx.name() + "': rate " + ctx.rate().ToString() +
                                " differs from '" + heli_name + "' (" + h->rate.ToString() +
                                "); the winds run at the helicopter's rate");
}

void Winds::Step(const StepInfo& s) {
  winds::WindInputs in;
  if (const auto* h = heli_.Get()) {
    in.altitude_down_m = h->altitude_down_m;
    in.groundspeed_mps = h->groundspeed_mps;
  } else {
    in.altitude_down_m = initial_altitude_down_m_;
  }
  const auto w = model_->Step(in, static_cast<std::int64_t>(s.step), s.dt_s, state_);
  msg::WindOutput m{};
  heli::ToMessage(w, model_id_, m);
  out_.Write(m);
}

AVFED_REGISTER_FEDERATE(Helicopter, "helicopter");
AVFED_REGISTER_FEDERATE(Winds, "winds");

}  // namespace avfed::avionics
