#include "avfed/models/pilot.hpp"

#include <cmath>

#include "avfed/models/sensor_errors.hpp"

namespace avfed::models::pilot {

void Validate(const PilotConfig& c, std::string_view path) {
  if (!(c.rate_hz >= 0.0)) ConfigFail(path, "rate_hz", "must be >= 0");
  for (std::size_t k = 0; k < c.script.size(); ++k) {
    const ScriptSegment& s = c.script[k];
    const std::string key = "script[" + std::to_string(k) + "]";
    if (!(s.start_s >= 0.0 && s.end_s > s.start_s)) ConfigFail(path, key + ".end_s", "needs 0 <= start_s < end_s");
    for (std::size_t i = 0; i < 4; ++i)
      if (s.channel[i] &&
          (std::fabs(s.from_m[i]) > c.max_displacement_m[i] || std::fabs(s.to_m[i]) > c.max_displacement_m[i]))
        ConfigFail(path, key + "." + kChannelKeys[i], "beyond the stick travel (max_displacement_m)");
  }
  if (c.source == PilotSource::kScript && c.script.empty())
    ConfigFail(path, "script", "the script source needs segments");
  if (c.source == PilotSource::kJoystick && c.joystick.device.empty())
    ConfigFail(ConfigKey(path, "joystick"), "device", "required for the joystick source");
}

Pilot::Pilot(const PilotConfig& c) : c_(c) { Validate(c_); }

PilotOutput Pilot::Step(double time_s, double /*dt_s*/, PilotState& s, const StickSample* stick) const {
  ++s.step;
  PilotOutput o;
  o.source = c_.source;
  if (!c_.enabled) return o;
  if (c_.source == PilotSource::kScript) {
    for (const ScriptSegment& seg : c_.script) {  // later segments win per channel
      if (!(time_s >= seg.start_s && time_s < seg.end_s)) continue;
      const double f = (time_s - seg.start_s) / (seg.end_s - seg.start_s);
      for (std::size_t i = 0; i < 4; ++i) {
        if (!seg.channel[i]) continue;
        o.displacement_m[i] = seg.from_m[i] + (seg.to_m[i] - seg.from_m[i]) * f;
        o.engaged[i] = seg.engaged;
      }
    }
  } else if (c_.source == PilotSource::kJoystick) {
    const StickSample x = stick ? *stick : StickSample{};
    for (std::size_t i = 0; i < 4; ++i) {
      const bool mapped = c_.joystick.axis[i] >= 0;
      o.displacement_m[i] = mapped ? x[i] * c_.joystick.throw_m[i] : 0.0;
      o.engaged[i] = mapped && c_.joystick.engaged;
    }
  }
  return o;
}

}  // namespace avfed::models::pilot
