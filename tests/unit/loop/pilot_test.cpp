// Pilot: scripted profile, the federate layer's evdev joystick (read from a file of input_event
// records, so no device is needed) feeding the model's stick samples, missing device, bad input.
#include <gtest/gtest.h>

#include <linux/input.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <string>

#include "avfed/avionics/joystick.hpp"
#include "avfed/model_config/pilot_config.hpp"
#include "avfed/models/pilot.hpp"
#include "avfed/models/sensor_errors.hpp"
#include "config_text.hpp"

using namespace avfed::models;
using namespace avfed::models::pilot;
using avfed::avionics::EvdevJoystick;

namespace {
PilotConfig Load(const std::string& text) {
  return avfed::test::ReadChecked(text, "pilot", avfed::model_config::ReadPilotConfig);
}
}  // namespace

TEST(Pilot, ScriptSegmentsHoldRampAndOverride) {
  const Pilot p(
      Load("[pilot]\nsource='script'\n"
           "[[pilot.script]]\nstart_s=1\nend_s=3\nlongitudinal_m=[0.0, 0.02]\n"
           "[[pilot.script]]\nstart_s=2\nend_s=4\nmode='override'\ncollective_m=0.01\n"));
  PilotState s = p.InitialState();
  EXPECT_FALSE(p.RealTimeOnly());
  PilotOutput o = p.Step(0.5, 0.5, s);
  EXPECT_EQ(o.displacement_m[0], 0.0);
  EXPECT_FALSE(o.engaged[1]);
  o = p.Step(2.0, 0.5, s);
  EXPECT_NEAR(o.displacement_m[0], 0.01, 1e-15);  // half-way along the ramp
  EXPECT_FALSE(o.engaged[0]);
  EXPECT_DOUBLE_EQ(o.displacement_m[1], 0.01);
  EXPECT_TRUE(o.engaged[1]);
  o = p.Step(3.5, 0.5, s);
  EXPECT_EQ(o.displacement_m[0], 0.0);
  EXPECT_TRUE(o.engaged[1]);
  o = p.Step(4.0, 0.5, s);
  EXPECT_FALSE(o.engaged[1]);
  EXPECT_EQ(o.source, PilotSource::kScript);
}

TEST(Pilot, EvdevJoystickReadsAbsoluteAxes) {
  char path[] = "/tmp/avfed_pilot_evdevXXXXXX";
  const int fd = mkstemp(path);
  ASSERT_GE(fd, 0);
  auto ev = [&](int code, int value) {
    input_event e{};
    e.type = EV_ABS;
    e.code = static_cast<unsigned short>(code);
    e.value = value;
    ASSERT_EQ(write(fd, &e, sizeof e), static_cast<ssize_t>(sizeof e));
  };
  ev(ABS_Y, -32768);  // stick full forward (inverted axis: +1)
  ev(ABS_X, 16384);   // lateral half right
  ev(ABS_X, 16383);   // the latest value wins
  ev(ABS_RZ, 100);    // inside the deadband
  close(fd);
  JoystickConfig jc;
  jc.device = path;
  EvdevJoystick dev(jc, "pilot.joystick.device");
  PilotConfig c;
  c.source = PilotSource::kJoystick;
  c.joystick = jc;
  const Pilot p(c);
  EXPECT_TRUE(p.RealTimeOnly());
  PilotState s = p.InitialState();
  const StickSample stick = dev.Read();
  const PilotOutput o = p.Step(0.0, 0.0, s, &stick);
  EXPECT_NEAR(o.displacement_m[0], 0.127, 1e-12);  // -32768 is beyond the midpoint-centred range: clamped to 1
  EXPECT_NEAR(o.displacement_m[2], 0.127 * (16383 + 0.5) / 32767.5, 1e-12);
  EXPECT_EQ(o.displacement_m[3], 0.0);
  EXPECT_TRUE(o.engaged[0]);
  std::remove(path);
}

TEST(Pilot, MissingDeviceAndBadInputAreClearErrors) {
  JoystickConfig jc;
  jc.device = "/dev/input/event_avfed_does_not_exist";
  try {
    EvdevJoystick j(jc, "federates.pilot.config.joystick.device");
    FAIL();
  } catch (const std::runtime_error& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("federates.pilot.config.joystick.device"), std::string::npos) << m;
    EXPECT_NE(m.find("event_avfed_does_not_exist"), std::string::npos) << m;
    EXPECT_NE(m.find("No such file"), std::string::npos) << m;
  }
  auto expect_key = [](const std::string& text, const std::string& key) {
    try {
      (void)Pilot(Load(text));
      ADD_FAILURE() << key;
    } catch (const avfed::fedkit::ScenarioError& e) {
      EXPECT_NE(std::string(e.what()).find(key), std::string::npos) << e.what();
    }
  };
  expect_key("[pilot]\nsource='joystick'\n", "pilot.joystick.device");
  expect_key("[pilot]\nsource='voice'\n", "pilot.source");
  expect_key("[pilot]\nsource='script'\n[[pilot.script]]\nstart_s=3\nend_s=1\nlateral_m=0.01\n",
             "pilot.script[0].end_s");
  expect_key("[pilot]\nsource='script'\n[[pilot.script]]\nstart_s=0\nend_s=1\nlateral_m=1.0\n",
             "pilot.script[0].lateral_m");
  expect_key("[pilot]\nsource='script'\n[[pilot.script]]\nstart_s=0\nend_s=1\nmode='both'\n", "pilot.script[0].mode");
  // The model checks its plain struct too: a joystick source without a device path.
  PilotConfig c;
  c.source = PilotSource::kJoystick;
  EXPECT_THROW(Pilot{c}, ConfigError);
  // Without a reading (none yet) the joystick source's stick is centred but held.
  c.joystick.device = "/dev/input/event0";
  const Pilot p(c);
  PilotState s = p.InitialState();
  const PilotOutput o = p.Step(0.0, 0.0, s);
  EXPECT_EQ(o.displacement_m[0], 0.0);
  EXPECT_TRUE(o.engaged[0]);
}
