#include "avfed/model_config/pilot_config.hpp"

#include "avfed/model_config/common.hpp"

namespace avfed::model_config {

namespace pl = models::pilot;

pl::PilotConfig ReadPilotConfig(const fedkit::Config& c) {
  pl::PilotConfig out;
  out.enabled = c.Bool("enabled", out.enabled);
  out.rate_hz = NonNegative(c, "rate_hz", out.rate_hz);
  const std::string source = c.String("source", "none");
  if (source == "none") {
    out.source = pl::PilotSource::kNone;
  } else if (source == "script") {
    out.source = pl::PilotSource::kScript;
  } else if (source == "joystick") {
    out.source = pl::PilotSource::kJoystick;
  } else {
    c.Fail("source", "unknown source \"" + source + "\" (none, script, joystick)");
  }
  out.max_displacement_m = Channels<4>(c, "max_displacement_m", out.max_displacement_m, true);
  for (const fedkit::Config& seg : c.Tables("script")) {
    pl::ScriptSegment s;
    s.start_s = seg.Number("start_s", 0.0);
    s.end_s = seg.Number("end_s", 0.0);
    const std::string mode = seg.String("mode", "add");
    if (mode == "override") {
      s.engaged = true;
    } else if (mode != "add") {
      seg.Fail("mode", "unknown mode \"" + mode + "\" (add, override)");
    }
    for (std::size_t i = 0; i < 4; ++i) {
      const std::string key = pl::kChannelKeys[i];
      if (!seg.Has(key)) continue;
      s.channel[i] = true;
      if (seg.IsArray(key)) {
        const auto v = Channels<2>(seg, key, {0.0, 0.0}, false);
        s.from_m[i] = v[0];
        s.to_m[i] = v[1];
      } else {
        s.from_m[i] = s.to_m[i] = seg.Number(key);
      }
    }
    out.script.push_back(s);
  }
  const fedkit::Config j = c.Table("joystick");
  pl::JoystickConfig& jc = out.joystick;
  jc.device = j.String("device", "");
  const auto axes = Channels<4>(j, "axes", {1, 6, 0, 5}, false);
  for (std::size_t i = 0; i < 4; ++i) jc.axis[i] = static_cast<int>(axes[i]);
  jc.throw_m = Channels<4>(j, "throw_m", jc.throw_m, true);
  if (j.Has("invert")) {
    const std::vector<bool> inv = j.Bools("invert");
    if (inv.size() != 4) j.Fail("invert", "needs 4 booleans");
    for (std::size_t i = 0; i < 4; ++i) jc.invert[i] = inv[i];
  }
  jc.deadband = NonNegative(j, "deadband", jc.deadband);
  jc.engaged = j.Bool("engaged", jc.engaged);
  if (out.source == pl::PilotSource::kJoystick && jc.device.empty())
    j.Fail("device", "required for the joystick source");
  CheckedBy(c, [&] { pl::Validate(out, c.path()); });
  return out;
}

}  // namespace avfed::model_config
