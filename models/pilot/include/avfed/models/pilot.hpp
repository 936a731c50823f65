// Pilot (SYSTEM.md 3.9 and 7; Whirlwind Summary Report 1: a pilot in the loop): stick
// displacements from a scripted profile of time-tagged segments or from a Linux joystick (evdev).
// The joystick is the only wall-clock edge of the loop: it sits behind the StickDevice interface,
// and a run with a device is real-time only (Pilot::RealTimeOnly()); batch runs use the script.
//
// Output: displacements from the control computer's trim stick (m, StickCommand's channel order
// and signs: longitudinal forward, collective up, lateral right, pedal right) and per channel
// whether the pilot holds it (engaged: the control computer outputs trim + displacement) or adds
// to the automatic command.
#pragma once
#include <array>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include <toml++/toml.h>

namespace avfed::models::pilot {

enum class PilotSource { kNone = 0, kScript = 1, kJoystick = 2 };

// One segment: the channels it names are active for start_s <= t < end_s, moving linearly from
// `from` to `to` displacement; `engaged` (mode = "override") or added (mode = "add").
struct ScriptSegment {
  double start_s = 0, end_s = 0;
  std::array<bool, 4> channel{};
  std::array<double, 4> from_m{}, to_m{};
  bool engaged = false;
};

struct JoystickConfig {
  std::string device;                        // /dev/input/eventN
  std::array<int, 4> axis{1, 6, 0, 5};       // ABS codes: Y, THROTTLE, X, RZ (linux/input-event-codes.h)
  std::array<double, 4> throw_m{0.127, 0.127, 0.127, 0.0762};  // displacement at full deflection
  std::array<bool, 4> invert{true, true, false, false};        // stick forward reads negative Y
  double deadband = 0.02;                    // fraction of full deflection
  bool engaged = true;                       // the pilot holds the mapped channels
};

struct PilotConfig {
  bool enabled = true;
  double rate_hz = 0.0;
  PilotSource source = PilotSource::kNone;
  std::vector<ScriptSegment> script;
  JoystickConfig joystick;
  std::array<double, 4> max_displacement_m{0.254, 0.254, 0.254, 0.1524};  // full stick travel
};

struct PilotOutput {
  std::array<double, 4> displacement_m{};
  std::array<bool, 4> engaged{};
  PilotSource source = PilotSource::kNone;
};

struct PilotState {
  std::uint64_t step = 0;
};

// A stick device: normalized deflections in [-1, 1] per channel (dB dC dS dR).
class StickDevice {
 public:
  virtual ~StickDevice() = default;
  virtual std::array<double, 4> Read() = 0;
};

// Linux evdev joystick. Throws std::runtime_error naming the key and the device when it cannot be
// opened ("pilot.joystick.device: cannot open /dev/input/event9: No such file or directory").
// Axis ranges from EVIOCGABS (default -32768..32767 when the file is not an input device).
class EvdevJoystick final : public StickDevice {
 public:
  explicit EvdevJoystick(const JoystickConfig& c);
  ~EvdevJoystick() override;
  EvdevJoystick(const EvdevJoystick&) = delete;
  EvdevJoystick& operator=(const EvdevJoystick&) = delete;
  std::array<double, 4> Read() override;  // drains pending events, non-blocking

 private:
  JoystickConfig c_;
  int fd_ = -1;
  std::array<int, 4> min_{}, max_{}, value_{};
};

class Pilot {
 public:
  // A joystick source needs a device (ConfigError "pilot.joystick.device" otherwise); a script
  // source ignores it.
  explicit Pilot(const PilotConfig& c, std::shared_ptr<StickDevice> device = nullptr);
  const PilotConfig& config() const { return c_; }
  bool RealTimeOnly() const { return c_.source == PilotSource::kJoystick; }
  PilotState InitialState() const { return {}; }
  PilotOutput Step(double time_s, double dt_s, PilotState& s) const;

 private:
  PilotConfig c_;
  std::shared_ptr<StickDevice> device_;
};

void Validate(const PilotConfig& c, std::string_view path = "pilot");

// [pilot]: enabled, rate_hz, source ("none" | "script" | "joystick"), max_displacement_m[4];
// [[pilot.script]]: start_s, end_s, mode ("add" | "override"), and any of longitudinal_m,
// collective_m, lateral_m, directional_m: a number (held) or [from, to] (linear ramp);
// [pilot.joystick]: device, axes[4] (ABS codes), throw_m[4], invert[4], deadband, engaged.
PilotConfig LoadPilotConfig(const toml::table& t, std::string_view path = "pilot");

}  // namespace avfed::models::pilot
