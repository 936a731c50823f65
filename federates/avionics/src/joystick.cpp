#include "avfed/avionics/joystick.hpp"

#include <fcntl.h>
#include <linux/input.h>
#include <sys/ioctl.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <stdexcept>

namespace avfed::avionics {

EvdevJoystick::EvdevJoystick(const models::pilot::JoystickConfig& c, const std::string& key) : c_(c) {
  fd_ = ::open(c_.device.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC);
  if (fd_ < 0) throw std::runtime_error(key + ": cannot open " + c_.device + ": " + std::strerror(errno));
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

models::pilot::StickSample EvdevJoystick::Read() {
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
  models::pilot::StickSample out{};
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

}  // namespace avfed::avionics
