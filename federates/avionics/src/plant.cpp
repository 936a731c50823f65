// Helicopter (TM X-3491 "Aircraft simulation model") and winds federates.
#include "avfed/avionics/plant.hpp"
#include "avfed/fedkit/plugins.hpp"
#include "avfed/avionics/topics.hpp"
#include "avfed/model_config/common.hpp"
#include "avfed/model_config/helicopter_config.hpp"
#include "avfed/model_config/winds_config.hpp"
#include "avfed/models/helicopter/messages.hpp"

namespace avfed::avionics {

namespace heli = avfed::models::helicopter;
namespace winds = avfed::models::winds;
namespace mc = avfed::model_config;
using fedkit::Context;
using fedkit::StepInfo;
using fedkit::Timing;

namespace {

heli::HelicopterModel LoadModel(const Context& ctx) {
  const auto& c = ctx.config();
  // Defaults: the installation's data files (share/avfed/helicopter).
  const std::string params = c.Has("parameters") ? c.Path("parameters") : fedkit::DataFile("helicopter/ch47b.toml");
  const std::string table = c.Has("table") ? c.Path("table") : fedkit::DataFile("helicopter/stabder_table.toml");
  auto cfg = mc::ReadHelicopterParameterFile(params);
  cfg.rate_hz = ctx.rate().ToDouble();
  mc::ReadHelicopterOptions(c, cfg);
  return heli::HelicopterModel(cfg, mc::ReadStabderTable(table));
}

// Memo "Helicopter initialization": [initial], or the guidance federate's first waypoints.
heli::InitialConditions ReadInitial(const Context& ctx) {
  const std::string guidance = ctx.config().String("guidance", "guidance");
  if (!ctx.scenario().Find(guidance)) return mc::ReadInitialConditions(ctx.config().Table("initial"));
  const fedkit::Config g = mc::ConfigOfFederate(ctx.config(), ctx.scenario(), guidance, "guidance");
  return mc::ReadInitialConditions(ctx.config().Table("initial"), &g);
}

}  // namespace

Helicopter::Helicopter(Context& ctx)
    : name_(ctx.name()),
      model_(LoadModel(ctx)),
      initial_(ReadInitial(ctx)),
      sticks_(ctx.In<msg::StickCommand>(ctx.config().String("stick_topic", topics::kControlSticks),
                                        Timing::kPreviousInstant)),
      guidance_(ctx.In<msg::GuidanceCommand>(ctx.config().String("guidance_topic", topics::kGuidance),
                                             Timing::kPreviousInstant)),
      wind_(ctx.In<msg::WindOutput>(ctx.config().String("wind_topic", topics::kWind))),
      out_(ctx.Out<msg::HelicopterOutput>(ctx.config().String("topic", topics::kHelicopter))) {}

void Helicopter::Step(const StepInfo& s) {
  heli::HelicopterInputs in;
  if (const auto* w = wind_.Get())
    in.wind_ned = Eigen::Vector3d(w->wind_ned_mps[0], w->wind_ned_mps[1], w->wind_ned_mps[2]);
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
    : heli_(ctx.In<msg::HelicopterOutput>(ctx.config().String("helicopter_topic", topics::kHelicopter),
                                          Timing::kPreviousInstant)),
      out_(ctx.Out<msg::WindOutput>(ctx.config().String("topic", topics::kWind))),
      initial_altitude_down_m_(ctx.config().Number("initial_altitude_down_m", 0.0)) {
  const auto& c = ctx.config();
  const winds::WindConfig w = mc::ReadWindConfig(c, ctx.seed(), ctx.name());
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
