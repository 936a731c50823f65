// Pilot (NASA TM X-3491 "Control Computer"; Whirlwind Summary Report 1: a pilot in the loop): stick
// displacements from a scripted profile of time-tagged segments or from a joystick. The model sees
// only stick samples (normalized deflections); the device itself is read by the federate layer
// (federates/avionics: the evdev joystick is the only wall-clock edge of the loop, so a run with a
// device is real-time only, Pilot::RealTimeOnly()); batch runs use the script.
//
// Output: displacements from the control computer's trim stick (m, StickCommand's channel order
// and signs: longitudinal forward, collective up, lateral right, pedal right) and per channel
// whether the pilot holds it (engaged: the control computer outputs trim + displacement) or adds
// to the automatic command.
#pragma once
#include <array>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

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

// Script keys of the four channels, StickCommand's order (dB dC dS dR).
inline constexpr std::array<const char*, 4> kChannelKeys = {"longitudinal_m", "collective_m", "lateral_m",
                                                            "directional_m"};

struct JoystickConfig {
  std::string device;                   // /dev/input/eventN
  std::array<int, 4> axis{1, 6, 0, 5};  // ABS codes: Y, THROTTLE, X, RZ (linux/input-event-codes.h)
  std::array<double, 4> throw_m{0.127, 0.127, 0.127, 0.0762};  // displacement at full deflection
  std::array<bool, 4> invert{true, true, false, false};        // stick forward reads negative Y
  double deadband = 0.02;                                      // fraction of full deflection
  bool engaged = true;                                         // the pilot holds the mapped channels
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

// One reading of the stick: normalized deflections in [-1, 1] per channel (dB dC dS dR), already
// inverted and dead-banded as JoystickConfig says.
using StickSample = std::array<double, 4>;

class Pilot {
 public:
  explicit Pilot(const PilotConfig& c);  // validates (ConfigError "pilot.<key>")
  const PilotConfig& config() const { return c_; }
  bool RealTimeOnly() const { return c_.source == PilotSource::kJoystick; }
  PilotState InitialState() const { return {}; }
  // `stick`: the joystick source's reading for this instant (nullptr: none yet, the stick is
  // centred); other sources ignore it.
  PilotOutput Step(double time_s, double dt_s, PilotState& s, const StickSample* stick = nullptr) const;

 private:
  PilotConfig c_;
};

// Throws ConfigError "<path>.<key>: ..." (script segments, travel, a joystick source without a
// device path).
void Validate(const PilotConfig& c, std::string_view path = "pilot");

}  // namespace avfed::models::pilot
