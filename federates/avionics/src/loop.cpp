// Estimator, guidance, control computer, pilot, ATC and cockpit federates.
#include "avfed/avionics/loop.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "avfed/avionics/topics.hpp"
#include "avfed/fedkit/log.hpp"
#include "avfed/fedkit/plugins.hpp"
#include "avfed/model_config/cockpit_config.hpp"
#include "avfed/model_config/common.hpp"
#include "avfed/model_config/control_config.hpp"
#include "avfed/model_config/estimator_config.hpp"
#include "avfed/model_config/guidance_config.hpp"
#include "avfed/model_config/navaid_config.hpp"
#include "avfed/model_config/navigator_config.hpp"
#include "avfed/model_config/pilot_config.hpp"
#include "avfed/models/cockpit.hpp"
#include "avfed/models/loop_msgs.hpp"

namespace avfed::avionics {

namespace m = avfed::models;
namespace mc = avfed::model_config;
using fedkit::Context;
using fedkit::StepInfo;
using fedkit::Timing;

namespace {

bool HasActiveKind(const Context& ctx, const std::string& kind) {
  for (const auto& f : ctx.scenario().federates)
    if (f.kind == kind && !f.rate.IsZero()) return true;
  return false;
}

// The attitude the avionics measure: the IMU attitude module when one runs, else the truth.
void Attitude(const fedkit::Input<msg::ImuAttitude>& imu, const fedkit::Input<msg::HelicopterOutput>& truth,
              double& roll, double& pitch, double& yaw) {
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
  return {a.valid,
          a.azimuth_rad,
          a.elevation_rad,
          a.range_m,
          a.nominal_azimuth_rad,
          a.nominal_elevation_rad,
          a.last_valid_time_s};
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
    : truth_(ctx.In<msg::HelicopterOutput>(topics::kHelicopter)),
      wind_(ctx.In<msg::WindOutput>(topics::kWind)),
      nav_(ctx.In<msg::NavigatorSolution>(ctx.config().String("navigator_topic", topics::kNavigator))),
      attitude_(ctx.In<msg::ImuAttitude>(topics::kImuAttitude)),
      rates_(ctx.In<msg::ImuBodyRate>(topics::kImuRateGyro)),
      force_(ctx.In<msg::ImuSpecificForce>(topics::kImuLinearAccelerometer)),
      air_(ctx.In<msg::AirData>(topics::kAirData)),
      guidance_(ctx.In<msg::GuidanceCommand>(ctx.config().String("guidance_topic", topics::kGuidance),
                                             Timing::kPreviousInstant)),
      out_(ctx.Out<msg::EstimatorOutput>(ctx.config().String("topic", topics::kEstimator))) {
  const fedkit::Config& c = ctx.config();
  // The navigator's and the navaids' settings are read from their own federates' tables.
  const std::string nav_name = c.String("navigator", "navigator");
  m::navigator::NavigatorConfig nav_cfg;
  if (ctx.scenario().Find(nav_name))
    nav_cfg = mc::ReadNavigatorConfig(mc::ConfigOfFederate(c, ctx.scenario(), nav_name, "navigator"));
  std::vector<m::navaid::NavaidModuleConfig> modules;
  for (const auto& n : c.Strings("navaids", std::vector<std::string>{})) {
    const fedkit::Config navaid = mc::ConfigOfFederate(c, ctx.scenario(), n, "navaids");
    std::string kind = ctx.scenario().Find(n)->kind;
    if (kind == "replay")  // a replayed navaid: its original kind, from the recorded scenario
      kind = navaid.Has("station") ? "mls" : navaid.Has("master") ? "range_difference" : "dme";
    NavaidInput in{kind, {}, {}, {}};
    if (kind == "dme") {
      modules.push_back({n, mc::ReadDmeConfig(navaid)});
      in.dme.emplace(ctx.In<msg::DmeRanges>(n));
    } else if (kind == "mls") {
      modules.push_back({n, mc::ReadMlsConfig(navaid)});
      in.mls.emplace(ctx.In<msg::MlsAngles>(n));
    } else if (kind == "range_difference") {
      modules.push_back({n, mc::ReadRangeDifferenceConfig(navaid)});
      in.rd.emplace(ctx.In<msg::RangeDifference>(n));
    } else {
      c.Fail("navaids", "'" + n + "' is a " + kind + ", not a dme, mls or range_difference federate");
    }
    navaids_.push_back(std::move(in));
  }
  model_.emplace(mc::ReadEstimatorConfig(c, nav_cfg, modules));
  state_ = model_->InitialState();
}

void Estimator::Step(const StepInfo& s) {
  m::estimator::EstimatorInputs in;
  const auto& h = truth_.Value();
  in.truth = {h.latitude_rad,
              h.longitude_rad,
              h.altitude_down_m,
              {h.velocity_ned_mps[0], h.velocity_ned_mps[1], h.velocity_ned_mps[2]}};
  if (const auto* w = wind_.Get()) in.wind_ned_mps = {w->wind_ned_mps[0], w->wind_ned_mps[1], w->wind_ned_mps[2]};
  if (const auto* n = nav_.Get()) {
    in.navigator.lat_rad = n->latitude_rad, in.navigator.lon_rad = n->longitude_rad, in.navigator.z_m = n->z_m;
    in.navigator.v_north_mps = n->north_mps, in.navigator.v_east_mps = n->east_mps,
    in.navigator.v_down_mps = n->down_mps;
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
    in.desired_lat_rad = in.navigator.lat_rad, in.desired_lon_rad = in.navigator.lon_rad,
    in.desired_z_m = in.navigator.z_m;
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
    : estimate_(ctx.In<msg::EstimatorOutput>(topics::kEstimator)),
      attitude_(ctx.In<msg::ImuAttitude>(topics::kImuAttitude)),
      truth_(ctx.In<msg::HelicopterOutput>(topics::kHelicopter)),
      atc_(ctx.In<msg::GuidanceOverride>(topics::kAtcOverride)),
      pilot_(ctx.In<msg::GuidanceOverride>(topics::kPilotOverride)),
      out_(ctx.Out<msg::GuidanceCommand>(ctx.config().String("topic", topics::kGuidance))) {
  // The STABDER table bounds the waypoints' own descent rates (read only when they are used).
  const auto cfg = mc::ReadGuidanceConfig(ctx.config(), fedkit::DataFile("helicopter/stabder_table.toml"));
  mc::CheckedBy(ctx.config(), [&] {
    m::guidance::ValidateOverrideSources(cfg, HasActiveKind(ctx, "atc"), HasActiveKind(ctx, "pilot"),
                                         ctx.config().path());
  });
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
    : guidance_(ctx.In<msg::GuidanceCommand>(topics::kGuidance)),
      attitude_(ctx.In<msg::ImuAttitude>(topics::kImuAttitude)),
      rates_(ctx.In<msg::ImuBodyRate>(topics::kImuRateGyro)),
      truth_(ctx.In<msg::HelicopterOutput>(topics::kHelicopter)),
      pilot_(ctx.In<msg::PilotStick>(topics::kPilotSticks)),
      out_(ctx.Out<msg::StickCommand>(ctx.config().String("topic", topics::kControlSticks))) {
  // Default table: the installation's (share/avfed/helicopter), looked up only when needed.
  const std::string default_table =
      ctx.config().Has("table") ? std::string() : fedkit::DataFile("helicopter/stabder_table.toml");
  auto cfg = mc::ReadControlConfig(ctx.config(), default_table);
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
    : model_(mc::ReadPilotConfig(ctx.config())),
      state_(model_.InitialState()),
      overrides_(mc::ReadOverrideScript(ctx.config(), "guidance")),
      sticks_(ctx.Out<msg::PilotStick>(topics::kPilotSticks)),
      override_(ctx.Out<msg::GuidanceOverride>(topics::kPilotOverride)),
      // "file:line:col: key 'federates.<name>.config.joystick.device'", for the error at Start.
      joystick_key_(ctx.config().Location("joystick") + ": key '" + ctx.config().path() + ".joystick.device'"),
      feel_(
          ctx.In<msg::ControlFeel>(ctx.config().String("feel_topic", topics::kControlFeel), Timing::kPreviousInstant)),
      name_(ctx.name()) {
  // A device is read on the wall clock: only a paced run keeps it repeatable to the instant.
  if (model_.RealTimeOnly() && ctx.scenario().realtime_factor <= 0)
    ctx.config().Fail("source", "a joystick needs a real-time run (avfed run --realtime 1); batch runs use the script");
}

Pilot::~Pilot() = default;

void Pilot::Start() {
  if (model_.RealTimeOnly()) joystick_ = std::make_unique<EvdevJoystick>(model_.config().joystick, joystick_key_);
}

void Pilot::Step(const StepInfo& s) {
  const m::pilot::StickSample stick = joystick_ ? joystick_->Read() : m::pilot::StickSample{};
  sticks_.Write(m::msgs::ToMsg(model_.Step(s.time_s, s.dt_s, state_, joystick_ ? &stick : nullptr), msg::Stamp{}));
  override_.Write(m::msgs::ToMsg(overrides_.At(s.time_s), 2, msg::Stamp{}));
  if (const auto* f = feel_.Get()) {
    ++feel_samples_;
    peak_column_n_ = std::max(peak_column_n_, std::abs(f->column_force_n));
    peak_wheel_n_ = std::max(peak_wheel_n_, std::abs(f->wheel_force_n));
    peak_pedal_n_ = std::max(peak_pedal_n_, std::abs(f->pedal_force_n));
    peak_buffet_ = std::max(peak_buffet_, f->buffet);
    if (f->stall_warning) stall_warning_s_ += s.dt_s;
  }
}

void Pilot::Finish() {
  if (feel_samples_ == 0) return;  // no airplane in the run: nothing was felt
  char line[256];
  std::snprintf(line, sizeof line,
                "control feel: peak column %.1f N, wheel %.1f N, pedal %.1f N, buffet %.2f, stall warning felt %.2f s",
                peak_column_n_, peak_wheel_n_, peak_pedal_n_, peak_buffet_, stall_warning_s_);
  log::Info("avfed pilot '" + name_ + "'", line);
}

Atc::Atc(Context& ctx)
    : commands_(mc::ReadOverrideScript(ctx.config(), "commands")),
      out_(ctx.Out<msg::GuidanceOverride>(topics::kAtcOverride)) {}

void Atc::Step(const StepInfo& s) { out_.Write(m::msgs::ToMsg(commands_.At(s.time_s), 1, msg::Stamp{})); }

Cockpit::Cockpit(Context& ctx)
    : truth_(ctx.In<msg::HelicopterOutput>(topics::kHelicopter)),
      out_(ctx.Out<msg::CockpitInstruments>(topics::kCockpit)) {
  model_.emplace(mc::ReadCockpitConfig(ctx.config()));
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
  in.specific_force_body_mps2 = {h.specific_force_body_mps2[0], h.specific_force_body_mps2[1],
                                 h.specific_force_body_mps2[2]};
  out_.Write(m::msgs::ToMsg(model_->Step(in, s.time_s, s.dt_s, state_), msg::Stamp{}));
}

AVFED_REGISTER_FEDERATE(Estimator, "estimator");
AVFED_REGISTER_FEDERATE(Guidance, "guidance");
AVFED_REGISTER_FEDERATE(Control, "control");
AVFED_REGISTER_FEDERATE(Pilot, "pilot");
AVFED_REGISTER_FEDERATE(Atc, "atc");
AVFED_REGISTER_FEDERATE(Cockpit, "cockpit");

}  // namespace avfed::avionics
