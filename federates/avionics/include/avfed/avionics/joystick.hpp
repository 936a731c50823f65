// The pilot's Linux evdev joystick: device I/O for the pilot federate, outside the pure model
// (which sees only models::pilot::StickSample readings).
#pragma once
#include <array>
#include <string>

#include "avfed/models/pilot.hpp"

namespace avfed::avionics {

class EvdevJoystick {
 public:
  // Opens the device (non-blocking). Throws std::runtime_error naming `key` and the path when it
  // cannot ("federates.pilot.config.joystick.device: cannot open /dev/input/event9: No such file
  // or directory"). Axis ranges from EVIOCGABS (-32768..32767 when the file is not an input
  // device, e.g. a recorded stream of input_event records).
  EvdevJoystick(const models::pilot::JoystickConfig& c, const std::string& key);
  ~EvdevJoystick();
  EvdevJoystick(const EvdevJoystick&) = delete;
  EvdevJoystick& operator=(const EvdevJoystick&) = delete;

  // Drains the pending events (never blocks) and returns the latest deflections, normalized to
  // [-1, 1], dead-banded and inverted as configured; unmapped axes read 0.
  models::pilot::StickSample Read();

 private:
  models::pilot::JoystickConfig c_;
  int fd_ = -1;
  std::array<int, 4> min_{}, max_{}, value_{};
};

}  // namespace avfed::avionics
