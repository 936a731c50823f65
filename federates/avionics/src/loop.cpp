// Estimator, guidance, control computer, pilot, ATC and cockpit federates (issue 5).
#include "avfed/avionics/loop.hpp"
#include "avfed/fedkit/plugins.hpp"

#include <cstdlib>

#include "avfed/models/cockpit.hpp"
#include "avfed/models/loop_msgs.hpp"
#include "avfed/models/navaid_toml.hpp"
#include "avfed/models/navigator_toml.hpp"

#include "wrapper_config.hpp"

namespace avfed::avionics {

namespace m = avfed::models;
using fedkit::Context;
using fedkit::StepInfo;
using fedkit::Timing;

namespace {


// Another federate's settings; for a replayer standing in for it, the original's (kept by
// `avfed replay` under `original`).
const toml::table& ConfigOf(const Context& ctx, const std::string& federate, const char* key) {
  const fedkit::FederateSpec* f = ctx.scenario().Find(federate);
  if (!f) ctx.config().Fail(key, "names '" + federate + "', which is not a federate of " + ctx.scenario().file);
  const toml::table& t = f->config->Raw();
  if (f->kind == "replay")
    if (const toml::table* o = t.get_as<toml::table>("original")) return *o;
  return t;
}

bool HasActiveKind(const Context& ctx, const std::string& kind) {
  for (const auto& f : ctx.scenario().federates)
    if (f.kind == kind && !f.rate.IsZero()) return true;
  return false;
}

// The attitude the avionics measure: the IMU attitude module when one runs, else the truth.
void Attitude(const fedkit::Input<msg::ImuAttitude>& imu, const fedkit::Input<msg::HelicopterOutput>& truth, double& roll,
              double& pitch, double& yaw) {
  if (const auto* a = imu.Get()) {
    roll = a->roll_rad, pitch = a->pitch_rad, yaw = a->heading_rad;
  } else if (const auto* h = truth.Get()) {
    roll = h->roll_rad, pitch = h->pitch_rad, yaw = h->yaw_rad;
  }
}

m::navaid::DmeOutput FromMsg(const msg::DmeRanges& d) {
  m::navaid::DmeOutput o;
  for (int i = 0; i < 3; ++i)
    o.channels[i] = {d.station_index[i], d.valid[i], d.range_m[i], d.nominal_range_m[i], d.last_valid_time_s[i]};
  return o;
}

m::navaid::MlsOutput FromMsg(const msg::MlsAngles& a) {
  return {a.valid, a.azimuth_rad, a.elevation_rad, a.range_m, a.nominal_azimuth_rad, a.nominal_elevation_rad, a.last_valid_time_s};
}

m::navaid::RangeDifferenceOutput FromMsg(const msg::RangeDifference& r) {
  m::navaid::RangeDifferenceOutput o;
  for (int i = 0; i < 2; ++i) {
    o.valid[i] = r.valid[i];
    o.updated[i] = r.updated[i];
    o.delta_range_m[i] = r.delta_range_m[i];
    o.nominal_delta_range_m[i] = r.nominal_delta_range_m[i];
    o.last_valid_time_s[i] = r.last_valid_time_s[i];
  }
  return o;
}

}  // namespace

Estimator::Estimator(Context& ctx)
    : truth_(ctx.In<msg::HelicopterOutput>("helicopter")),
      wind_(ctx.In<msg::WindOutput>("wind")),
      nav_(ctx.In<msg::NavigatorSolution>(ctx.config().String("navigator_topic", "navigator"))),
      attitude_(ctx.In<msg::ImuAttitude>("imu_attitude")),
      rates_(ctx.In<msg::ImuBodyRate>("imu_rate_gyro")),
      force_(ctx.In<msg::ImuSpecificForce>("imu_linear_accelerometer")),
      air_(ctx.In<msg::AirData>("air_data")),
      guidance_(ctx.In<msg::GuidanceCommand>(ctx.config().String("guidance_topic", "guidance"), Timing::kPreviousInstant)),
      out_(ctx.Out<msg::EstimatorOutput>(ctx.config().String("topic", "estimator"))) {
  const std::string nav_name = ctx.config().String("navigator", "navigator");
  m::navigator::NavigatorConfig nav_cfg;
  if (ctx.scenario().Find(nav_name))
    nav_cfg = m::navigator::LoadNavigatorConfig(ConfigOf(ctx, nav_name, "navigator"), "federates." + nav_name + ".config");
  std::vector<m::navaid::NavaidModuleConfig> modules;
  for (const auto& n : ctx.config().Strings("navaids", std::vector<std::string>{})) {
    const fedkit::FederateSpec* f = ctx.scenario().Find(n);
    if (!f) ctx.config().Fail("navaids", "names '" + n + "', which is not a federate of " + ctx.scenario().file);
    const std::string path = "federates." + n + ".config";
    std::string kind = f->kind;
    if (kind == "replay") {  // a replayed navaid: its original kind, from the recorded scenario
      const toml::table& o = ConfigOf(ctx, n, "navaids");
      kind = o.contains("station") ? "mls" : o.contains("master") ? "range_difference" : "dme";
    }
    const toml::table& raw = ConfigOf(ctx, n, "navaids");
    NavaidInput in{kind, {}, {}, {}};
    if (kind == "dme") {
      modules.push_back({n, m::navaid::LoadDmeConfig(raw, path)});
      in.dme.emplace(ctx.In<msg::DmeRanges>(n));
    } else if (kind == "mls") {
      modules.push_back({n, m::navaid::LoadMlsConfig(raw, path)});
      in.mls.emplace(ctx.In<msg::MlsAngles>(n));
    } else if (kind == "range_difference") {
      modules.push_back({n, m::navaid::LoadRangeDifferenceConfig(raw, path)});
      in.rd.emplace(ctx.In<msg::RangeDifference>(n));
    } else {
      ctx.config().Fail("navaids", "'" + n + "' is a " + kind + ", not a dme, mls or range_difference federate");
    }
    navaids_.push_back(std::move(in));
  }
  model_.emplace(m::estimator::LoadEstimatorConfig(ModelTable(ctx, {"navigator", "navaids", "topic", "navigator_topic", "guidance_topic"}),
                                                   nav_cfg, modules, PathOf(ctx)));
  state_ = model_->InitialState();
}

void Estimator::Step(const StepInfo& s) {
  m::estimator::EstimatorInputs in;
  const auto& h = truth_.Value();
  in.truth = {h.latitude_rad, h.longitude_rad, h.altitude_down_m, {h.velocity_ned_mps[0], h.velocity_ned_mps[1], h.velocity_ned_mps[2]}};
  if (const auto* w = wind_.Get()) in.wind_ned_mps = {w->wind_ned_mps[0], w->wind_ned_mps[1], w->wind_ned_mps[2]};
  if (const auto* n = nav_.Get()) {
    in.navigator.lat_rad = n->latitude_rad, in.navigator.lon_rad = n->longitude_rad, in.navigator.z_m = n->z_m;
    in.navigator.v_north_mps = n->north_mps, in.navigator.v_east_mps = n->east_mps, in.navigator.v_down_mps = n->down_mps;
    in.navigator.tilt_north_rad = n->tilt_north_rad, in.navigator.tilt_east_rad = n->tilt_east_rad;
    in.navigator.tilt_down_rad = n->tilt_down_rad;
  } else {
    in.navigator.lat_rad = h.latitude_rad, in.navigator.lon_rad = h.longitude_rad, in.navigator.z_m = h.altitude_down_m;
    in.navigator.v_north_mps = h.velocity_ned_mps[0], in.navigator.v_east_mps = h.velocity_ned_mps[1];
    in.navigator.v_down_mps = h.velocity_ned_mps[2];
  }
  // Before guidance has published (and without guidance) the navigator's position stands in.
  if (const auto* g = guidance_.Get()) {
    in.desired_lat_rad = g->nominal_latitude_rad, in.desired_lon_rad = g->nominal_longitude_rad;
    in.desired_z_m = g->nominal_altitude_down_m;
  } else {
    in.desired_lat_rad = in.navigator.lat_rad, in.desired_lon_rad = in.navigator.lon_rad, in.desired_z_m = in.navigator.z_m;
  }
  if (const auto* a = air_.Get()) in.air_velocity_body = Eigen::Vector3d(a->u_mps, a->v_mps, a->w_mps);
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) in.c_b_n(r, c) = h.dcm_body_to_ned[3 * r + c];
  if (const auto* f = force_.Get()) in.specific_force_b = Eigen::Vector3d(f->fx_mps2, f->fy_mps2, f->fz_mps2);
  if (const auto* g = rates_.Get()) in.rates_b = Eigen::Vector3d(g->p_rad_s, g->q_rad_s, g->r_rad_s);
  for (auto& n : navaids_) {
    if (n.dme) in.dme.push_back(n.dme->Has() ? std::optional(FromMsg(*n.dme->Get())) : std::nullopt);
    if (n.mls) in.mls.push_back(n.mls->Has() ? std::optional(FromMsg(*n.mls->Get())) : std::nullopt);
    if (n.rd) in.range_difference.push_back(n.rd->Has() ? std::optional(FromMsg(*n.rd->Get())) : std::nullopt);
  }
  out_.Write(m::msgs::ToMsg(model_->Step(in, s.time_s, s.dt_s, state_), msg::Stamp{}));
}

Guidance::Guidance(Context& ctx)
    : estimate_(ctx.In<msg::EstimatorOutput>("estimator")),
      attitude_(ctx.In<msg::ImuAttitude>("imu_attitude")),
      truth_(ctx.In<msg::HelicopterOutput>("helicopter")),
      atc_(ctx.In<msg::GuidanceOverride>("atc_override")),
      pilot_(ctx.In<msg::GuidanceOverride>("pilot_override")),
      out_(ctx.Out<msg::GuidanceCommand>(ctx.config().String("topic", "guidance"))) {
  const auto cfg = m::guidance::LoadGuidanceConfig(ModelTable(ctx, {"topic"}), PathOf(ctx));
  m::guidance::ValidateOverrideSources(cfg, HasActiveKind(ctx, "atc"), HasActiveKind(ctx, "pilot"), PathOf(ctx));
  model_.emplace(cfg);
  state_ = model_->InitialState();
}

void Guidance::Step(const StepInfo& s) {
  m::guidance::GuidanceInputs in;
  m::msgs::FromMsg(estimate_.Value(), in);
  Attitude(attitude_, truth_, in.roll_rad, in.pitch_rad, in.yaw_rad);
  if (const auto* a = atc_.Get()) m::msgs::FromMsg(*a, in.atc);
  if (const auto* p = pilot_.Get()) m::msgs::FromMsg(*p, in.pilot);
  out_.Write(m::msgs::ToMsg(model_->Step(in, s.time_s, s.dt_s, state_), msg::Stamp{}));
}

Control::Control(Context& ctx)
    : guidance_(ctx.In<msg::GuidanceCommand>("guidance")),
      attitude_(ctx.In<msg::ImuAttitude>("imu_attitude")),
      rates_(ctx.In<msg::ImuBodyRate>("imu_rate_gyro")),
      truth_(ctx.In<msg::HelicopterOutput>("helicopter")),
      pilot_(ctx.In<msg::PilotStick>("pilot_sticks")),
      out_(ctx.Out<msg::StickCommand>(ctx.config().String("topic", "control_sticks"))) {
  toml::table t = ModelTable(ctx, {"topic"});
  if (!t.contains("table")) t.insert("table", fedkit::DataFile("helicopter/stabder_table.toml"));
  auto cfg = m::control::LoadControlConfig(t, PathOf(ctx));
  cfg.rate_hz = ctx.rate().ToDouble();
  model_.emplace(cfg);
  state_ = model_->InitialState();
}

void Control::Step(const StepInfo& s) {
  m::control::ControlInputs in;
  m::msgs::FromMsg(guidance_.Value(), in);
  Attitude(attitude_, truth_, in.roll_rad, in.pitch_rad, in.yaw_rad);
  if (const auto* g = rates_.Get())
    in.rates_radps = {g->p_rad_s, g->q_rad_s, g->r_rad_s};
  else if (const auto* h = truth_.Get())
    in.rates_radps = {h->rates_body_radps[0], h->rates_body_radps[1], h->rates_body_radps[2]};
  if (const auto* p = pilot_.Get()) m::msgs::FromMsg(*p, in.pilot);
  out_.Write(m::msgs::ToMsg(model_->Step(in, s.time_s, s.dt_s, state_), msg::Stamp{}));
}

Pilot::Pilot(Context& ctx)
    : sticks_(ctx.Out<msg::PilotStick>("pilot_sticks")), override_(ctx.Out<msg::GuidanceOverride>("pilot_override")) {
  toml::table t = ModelTable(ctx, {"guidance"});
  const auto cfg = m::pilot::LoadPilotConfig(t, PathOf(ctx));
  std::shared_ptr<m::pilot::StickDevice> device;
  if (cfg.source == m::pilot::PilotSource::kJoystick) {
    // A device is read on the wall clock: only a paced run keeps it repeatable to the instant.
    if (ctx.scenario().realtime_factor <= 0)
      ctx.config().Fail("source", "a joystick needs a real-time run (avfed run --realtime 1); batch runs use the script");
    device = std::make_shared<m::pilot::EvdevJoystick>(cfg.joystick);
  }
  model_.emplace(cfg, device);
  state_ = model_->InitialState();
  overrides_ = m::guidance::LoadOverrideScript(ctx.config().Raw(), PathOf(ctx), "guidance");
}

void Pilot::Step(const StepInfo& s) {
  sticks_.Write(m::msgs::ToMsg(model_->Step(s.time_s, s.dt_s, state_), msg::Stamp{}));
  override_.Write(m::msgs::ToMsg(overrides_.At(s.time_s), 2, msg::Stamp{}));
}

Atc::Atc(Context& ctx)
    : commands_(m::guidance::LoadOverrideScript(ctx.config().Raw(), PathOf(ctx), "commands")),
      out_(ctx.Out<msg::GuidanceOverride>("atc_override")) {}

void Atc::Step(const StepInfo& s) { out_.Write(m::msgs::ToMsg(commands_.At(s.time_s), 1, msg::Stamp{})); }

Cockpit::Cockpit(Context& ctx)
    : truth_(ctx.In<msg::HelicopterOutput>("helicopter")), out_(ctx.Out<msg::CockpitInstruments>("cockpit")) {
  model_.emplace(m::cockpit::LoadCockpitConfig(ctx.config().Raw(), PathOf(ctx)));
  state_ = model_->InitialState();
}

void Cockpit::Step(const StepInfo& s) {
  const auto& h = truth_.Value();
  m::cockpit::CockpitInputs in;
  in.velocity_body_mps = {h.velocity_body_mps[0], h.velocity_body_mps[1], h.velocity_body_mps[2]};
  in.true_airspeed_mps = h.true_airspeed_mps;
  in.height_m = -h.altitude_down_m;
  in.roll_rad = h.roll_rad, in.pitch_rad = h.pitch_rad, in.yaw_rad = h.yaw_rad;
  in.yaw_rate_radps = h.euler_rates_radps[2];
  in.specific_force_body_mps2 = {h.specific_force_body_mps2[0], h.specific_force_body_mps2[1], h.specific_force_body_mps2[2]};
  out_.Write(m::msgs::ToMsg(model_->Step(in, s.time_s, s.dt_s, state_), msg::Stamp{}));
}

AVFED_REGISTER_FEDERATE(Estimator, "estimator");
AVFED_REGISTER_FEDERATE(Guidance, "guidance");
AVFED_REGISTER_FEDERATE(Control, "control");
AVFED_REGISTER_FEDERATE(Pilot, "pilot");
AVFED_REGISTER_FEDERATE(Atc, "atc");
AVFED_REGISTER_FEDERATE(Cockpit, "cockpit");

}  // namespace avfed::avionics
