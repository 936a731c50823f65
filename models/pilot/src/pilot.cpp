#include "avfed/models/pilot.hpp"

#include <fcntl.h>
#include <linux/input.h>
#include <sys/ioctl.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <stdexcept>

#include "avfed/models/toml_config.hpp"

namespace avfed::models::pilot {
namespace {
constexpr std::array<const char*, 4> kChannelKeys = {"longitudinal_m", "collective_m", "lateral_m", "directional_m"};
}

EvdevJoystick::EvdevJoystick(const JoystickConfig& c) : c_(c) {
  fd_ = ::open(c_.device.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC);
  if (fd_ < 0)
    throw std::runtime_error("pilot.joystick.device: cannot open " + c_.device + ": " + std::strerror(errno));
  for (std::size_t i = 0; i < 4; ++i) {
    input_absinfo info{};
    if (c_.axis[i] >= 0 && ::ioctl(fd_, EVIOCGABS(c_.axis[i]), &info) == 0 && info.maximum > info.minimum) {
      min_[i] = info.minimum;
      max_[i] = info.maximum;
      value_[i] = info.value;
    } else {
      min_[i] = -32768;
      max_[i] = 32767;
      value_[i] = 0;
    }
  }
}

EvdevJoystick::~EvdevJoystick() {
  if (fd_ >= 0) ::close(fd_);
}

std::array<double, 4> EvdevJoystick::Read() {
  input_event ev[64];
  for (;;) {
    const ssize_t n = ::read(fd_, ev, sizeof ev);
    if (n <= 0) break;
    for (std::size_t k = 0; k < static_cast<std::size_t>(n) / sizeof(input_event); ++k) {
      if (ev[k].type != EV_ABS) continue;
      for (std::size_t i = 0; i < 4; ++i)
        if (ev[k].code == c_.axis[i]) value_[i] = ev[k].value;
    }
    if (static_cast<std::size_t>(n) < sizeof ev) break;
  }
  std::array<double, 4> out{};
  for (std::size_t i = 0; i < 4; ++i) {
    if (c_.axis[i] < 0) continue;
    const double mid = 0.5 * (static_cast<double>(min_[i]) + max_[i]);
    const double half = 0.5 * (static_cast<double>(max_[i]) - min_[i]);
    double x = std::clamp((value_[i] - mid) / half, -1.0, 1.0);
    if (std::fabs(x) < c_.deadband) x = 0.0;
    out[i] = c_.invert[i] ? -x : x;
  }
  return out;
}

void Validate(const PilotConfig& c, std::string_view path) {
  if (!(c.rate_hz >= 0.0)) cfg::Fail(path, "rate_hz", "must be >= 0");
  for (std::size_t k = 0; k < c.script.size(); ++k) {
    const ScriptSegment& s = c.script[k];
    const std::string key = "script[" + std::to_string(k) + "]";
    if (!(s.start_s >= 0.0 && s.end_s > s.start_s)) cfg::Fail(path, key + ".end_s", "needs 0 <= start_s < end_s");
    for (std::size_t i = 0; i < 4; ++i)
      if (s.channel[i] && (std::fabs(s.from_m[i]) > c.max_displacement_m[i] || std::fabs(s.to_m[i]) > c.max_displacement_m[i]))
        cfg::Fail(path, key + "." + kChannelKeys[i], "beyond the stick travel (max_displacement_m)");
  }
  if (c.source == PilotSource::kScript && c.script.empty()) cfg::Fail(path, "script", "the script source needs segments");
}

Pilot::Pilot(const PilotConfig& c, std::shared_ptr<StickDevice> device) : c_(c), device_(std::move(device)) {
  Validate(c_);
  if (c_.source == PilotSource::kJoystick && !device_)
    cfg::Fail("pilot.joystick", "device", "a joystick source needs a device (batch runs use the script source)");
}

PilotOutput Pilot::Step(double time_s, double /*dt_s*/, PilotState& s) const {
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
    const std::array<double, 4> x = device_->Read();
    for (std::size_t i = 0; i < 4; ++i) {
      const bool mapped = c_.joystick.axis[i] >= 0;
      o.displacement_m[i] = mapped ? x[i] * c_.joystick.throw_m[i] : 0.0;
      o.engaged[i] = mapped && c_.joystick.engaged;
    }
  }
  return o;
}

PilotConfig LoadPilotConfig(const toml::table& t, std::string_view path) {
  cfg::RejectUnknownKeys(t, path, {"enabled", "rate_hz", "source", "max_displacement_m", "script", "joystick"});
  PilotConfig c;
  c.enabled = cfg::GetBool(t, path, "enabled", c.enabled);
  c.rate_hz = cfg::GetNonNegative(t, path, "rate_hz", c.rate_hz);
  const std::string source = cfg::GetString(t, path, "source", "none");
  if (source == "none") {
    c.source = PilotSource::kNone;
  } else if (source == "script") {
    c.source = PilotSource::kScript;
  } else if (source == "joystick") {
    c.source = PilotSource::kJoystick;
  } else {
    cfg::Fail(path, "source", "unknown source \"" + source + "\" (none, script, joystick)");
  }
  c.max_displacement_m = cfg::GetVector<4>(t, path, "max_displacement_m", c.max_displacement_m, true);
  if (const auto* arr = t["script"].as_array()) {
    std::size_t k = 0;
    for (const auto& node : *arr) {
      const std::string p = cfg::Join(path, "script[" + std::to_string(k++) + "]");
      const auto* seg = node.as_table();
      if (!seg) throw ConfigError(p + ": must be a table");
      cfg::RejectUnknownKeys(*seg, p, {"start_s", "end_s", "mode", "longitudinal_m", "collective_m", "lateral_m",
                                       "directional_m"});
      ScriptSegment s;
      s.start_s = cfg::GetDouble(*seg, p, "start_s", 0.0);
      s.end_s = cfg::GetDouble(*seg, p, "end_s", 0.0);
      const std::string mode = cfg::GetString(*seg, p, "mode", "add");
      if (mode == "override") {
        s.engaged = true;
      } else if (mode != "add") {
        cfg::Fail(p, "mode", "unknown mode \"" + mode + "\" (add, override)");
      }
      for (std::size_t i = 0; i < 4; ++i) {
        const auto node_i = (*seg)[kChannelKeys[i]];
        if (!node_i) continue;
        s.channel[i] = true;
        if (node_i.is_array()) {
          std::array<double, 2> v = cfg::GetVector<2>(*seg, p, kChannelKeys[i], {0.0, 0.0}, false);
          s.from_m[i] = v[0];
          s.to_m[i] = v[1];
        } else {
          s.from_m[i] = s.to_m[i] = cfg::GetDouble(*seg, p, kChannelKeys[i], 0.0);
        }
      }
      c.script.push_back(s);
    }
  }
  if (const auto* j = t["joystick"].as_table()) {
    const std::string p = cfg::Join(path, "joystick");
    cfg::RejectUnknownKeys(*j, p, {"device", "axes", "throw_m", "invert", "deadband", "engaged"});
    JoystickConfig& jc = c.joystick;
    jc.device = cfg::GetString(*j, p, "device", "");
    std::array<double, 4> axes{1, 6, 0, 5};
    axes = cfg::GetVector<4>(*j, p, "axes", axes, false);
    for (std::size_t i = 0; i < 4; ++i) jc.axis[i] = static_cast<int>(axes[i]);
    jc.throw_m = cfg::GetVector<4>(*j, p, "throw_m", jc.throw_m, true);
    if (const auto* inv = (*j)["invert"].as_array()) {
      if (inv->size() != 4) cfg::Fail(p, "invert", "needs 4 booleans");
      for (std::size_t i = 0; i < 4; ++i) {
        const auto b = (*inv)[i].value<bool>();
        if (!b) cfg::Fail(p, "invert", "needs 4 booleans");
        jc.invert[i] = *b;
      }
    }
    jc.deadband = cfg::GetNonNegative(*j, p, "deadband", jc.deadband);
    jc.engaged = cfg::GetBool(*j, p, "engaged", jc.engaged);
  }
  if (c.source == PilotSource::kJoystick && c.joystick.device.empty())
    cfg::Fail(cfg::Join(path, "joystick"), "device", "required for the joystick source");
  Validate(c, path);
  return c;
}

}  // namespace avfed::models::pilot
