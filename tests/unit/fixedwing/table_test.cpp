// Coefficient tables (R-64's point-by-point data) and the data reader's errors.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <regex>
#include <sstream>
#include <string>

#include "avfed/fedkit/scenario.hpp"
#include "avfed/model_config/fixedwing_config.hpp"
#include "avfed/models/fixedwing/airplane.hpp"
#include "avfed/models/fixedwing/table.hpp"

namespace fw = avfed::models::fixedwing;
namespace mc = avfed::model_config;

namespace {

const std::string kData = std::string(AVFED_TEST_SOURCE_DIR) + "/models/fixedwing/data/";

std::string ReadText(const std::string& path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// A multilinear function of five variables: multilinear interpolation must reproduce it exactly
// anywhere inside the grid, whatever the (uneven) spacing.
double Multilinear(const std::array<double, 5>& x) {
  return 1.5 + 2 * x[0] - 0.5 * x[1] + 0.25 * x[0] * x[2] - x[3] * x[4] + 0.1 * x[0] * x[1] * x[2] * x[3] * x[4];
}

}  // namespace

TEST(FixedwingTable, FiveDimensionalInterpolationIsExactForMultilinearFunctions) {
  fw::Table5D t;
  t.axes = {std::vector<double>{-1, 0, 0.5, 2}, {0, 1, 3}, {-2, 2}, {0, 0.1, 0.7, 1}, {1, 4}};
  std::array<double, 5> x{};
  for (double a : t.axes[0])
    for (double b : t.axes[1])
      for (double c : t.axes[2])
        for (double d : t.axes[3])
          for (double e : t.axes[4]) t.values.push_back(Multilinear({a, b, c, d, e}));
  ASSERT_NO_THROW(t.Validate("t"));
  const std::array<std::array<double, 5>, 4> points = {
      {{0.3, 2.2, -1.1, 0.05, 3.9}, {-0.99, 0.01, 1.99, 0.99, 1.01}, {1.7, 1.5, 0.0, 0.4, 2.5}, {0.5, 1, 2, 0.7, 4}}};
  for (const auto& p : points) {
    bool clamped = false;
    EXPECT_NEAR(t.Lookup(p, clamped), Multilinear(p), 1e-12);
    EXPECT_FALSE(clamped);
  }
  (void)x;
}

TEST(FixedwingTable, OutOfRangeIsClampedAndFlagged) {
  fw::Table2D t;
  t.axes = {std::vector<double>{0, 10}, {0, 1}};
  t.values = {0, 1, 10, 11};
  bool clamped = false;
  EXPECT_DOUBLE_EQ(t.Lookup({5, 0.5}, clamped), 5.5);
  EXPECT_FALSE(clamped);
  EXPECT_DOUBLE_EQ(t.Lookup({20, 0.5}, clamped), 10.5);  // held at the end, not extrapolated
  EXPECT_TRUE(clamped);
  clamped = false;
  EXPECT_DOUBLE_EQ(t.Lookup({-3, -1}, clamped), 0);
  EXPECT_TRUE(clamped);
  clamped = false;
  EXPECT_DOUBLE_EQ(t.Lookup({std::nan(""), 0}, clamped), 0);  // NaN never indexes outside the grid
  EXPECT_TRUE(clamped);
}

TEST(FixedwingTable, ValidateRejectsBadShapes) {
  fw::Table1D t;
  t.axes = {std::vector<double>{0, 1, 1}};
  t.values = {0, 1, 2};
  EXPECT_THROW(t.Validate("x"), fw::TableError);
  t.axes = {std::vector<double>{0, 1, 2}};
  t.values = {0, 1};
  try {
    t.Validate("lift_basic");
    FAIL();
  } catch (const fw::TableError& e) {
    EXPECT_NE(std::string(e.what()).find("lift_basic: 2 values for 3 grid points"), std::string::npos) << e.what();
  }
}

TEST(FixedwingData, BothDataSetsLoad) {
  for (const char* f : {"c172_class.toml", "dc3_class.toml"}) {
    const fw::Config c = mc::LoadAirplaneFile(kData + f);
    EXPECT_GT(c.mass_kg, 0) << f;
    EXPECT_TRUE(c.aero.lift_basic.Present()) << f;
    EXPECT_TRUE(c.aero.elevator_hinge.Present()) << f;  // the five-variable table f38
    EXPECT_NO_THROW(fw::AirplaneModel{c}) << f;
  }
  const fw::Config twin = mc::LoadAirplaneFile(kData + "dc3_class.toml");
  EXPECT_EQ(twin.engines.size(), 2u);
  // Angle axes are degrees in the file and radians in the model.
  EXPECT_NEAR(twin.aero.lift_basic.axes[0].back(), 30 * M_PI / 180, 1e-12);
}

namespace {
// Applies one edit to the light-airplane file and returns the reader's error message.
std::string ErrorAfter(const std::string& from, const std::string& to) {
  std::string text = ReadText(kData + "c172_class.toml");
  const auto at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  text.replace(at, from.size(), to);
  try {
    mc::ParseAirplaneText(text, "edited.toml");
  } catch (const avfed::fedkit::ScenarioError& e) {
    return e.what();
  }
  ADD_FAILURE() << "no error after replacing '" << from << "'";
  return "";
}
}  // namespace

TEST(FixedwingData, ErrorsNameTheFileAndTheKey) {
  // Every message starts with the file and the key's line and column, then names the key.
  auto expect = [](const std::string& message, const std::string& what) {
    EXPECT_TRUE(std::regex_search(message, std::regex("^edited\\.toml:[0-9]+:[0-9]+: "))) << message;
    EXPECT_NE(message.find(what), std::string::npos) << message;
  };
  // Missing axis.
  expect(ErrorAfter("flap = [0, 10, 20, 30]\nthrust_coefficient = [0, 1]\nvalues = [[[-0.46",
                    "thrust_coefficient = [0, 1]\nvalues = [[[-0.46"),
         "key 'tables.lift_basic.flap': missing axis");
  // Non-monotonic axis.
  expect(ErrorAfter("advance_ratio = [0, 0.2, 0.4,", "advance_ratio = [0, 0.4, 0.2,"),
         "key 'engines[0].thrust_per_power.advance_ratio': axis is not strictly increasing at point 3");
  // Wrong lengths.
  expect(ErrorAfter("rudder = [-25, 25]\nvalues = [-0.0815941", "rudder = [-25, 0, 25]\nvalues = [-0.0815941"),
         "key 'tables.side_rudder.values': 2 entries where axis 1 has 3 points");
  // Axis order stated wrongly.
  expect(ErrorAfter("axes = [\"alpha\", \"flap\", \"thrust_coefficient\"]",
                    "axes = [\"flap\", \"alpha\", \"thrust_coefficient\"]"),
         "key 'tables.lift_basic.axes': must be [alpha, flap, thrust_coefficient]");
  // Unknown table and unknown key (a typo must not silently zero a coefficient).
  expect(ErrorAfter("[tables.lift_elevator]", "[tables.lift_elevatr]"),
         "key 'tables.lift_elevatr': is not a known setting here");
  expect(ErrorAfter("mass_kg = 1043.3", "mass_kg = 1043.3\nwing_aera_m2 = 16"),
         "key 'airplane.wing_aera_m2': is not a known setting here");
  expect(ErrorAfter("mass_kg = 1043.3", "mass = 1043.3"), "key 'airplane.mass_kg': is required");
  // A value that is not a number.
  expect(ErrorAfter("values = [1.65,", "values = [\"x\","),
         "key 'engines[0].thrust_per_power.values': [0]: must be a number");
  // Malformed file: the line and column are named.
  expect(ErrorAfter("[airplane]", "[airplane"), "");
  // A missing required table.
  expect(ErrorAfter("[tables.pitch_basic]", "[tables.pitch_mach_unused]"), "pitch_mach_unused");
  EXPECT_THROW(mc::LoadAirplaneFile(kData + "no-such-file.toml"), avfed::fedkit::ScenarioError);
}

TEST(FixedwingData, OutOfRangeLookupsAreCountedPerTable) {
  fw::AirplaneModel model(mc::LoadAirplaneFile(kData + "c172_class.toml"));
  auto trim = model.Trim({.airspeed_mps = 50, .altitude_m = 1000});
  fw::State s = trim.state;
  fw::Outputs y = model.Step(trim.inputs, 0.02, s);
  EXPECT_EQ(y.clamped_lookups, 0);
  // Sideslip of 30 deg is beyond every beta axis (+-20 deg): those tables clamp, and are counted.
  s.velocity_body = Eigen::Vector3d(50 * std::cos(0.52), 50 * std::sin(0.52), 2);
  y = model.Step(trim.inputs, 0.02, s);
  EXPECT_GT(y.clamped_lookups, 0);
  const int side = static_cast<int>(fw::TableIndex::side_sideslip);
  EXPECT_EQ(s.clamped[side], 1);
  EXPECT_EQ(fw::AirplaneModel::ClampCounterName(side), "side_sideslip");
  EXPECT_NE(fw::AirplaneModel::ClampSummary(s.clamped).find("side_sideslip 1"), std::string::npos);
  EXPECT_EQ(fw::AirplaneModel::ClampSummary(fw::ClampCounts{}), "");
  EXPECT_EQ(s.clamped[static_cast<int>(fw::TableIndex::lift_basic)], 0);
}

TEST(FixedwingModel, ANonFiniteStateIsAnErrorNamingTheStateAndTime) {
  fw::AirplaneModel model(mc::LoadAirplaneFile(kData + "dc3_class.toml"));
  auto trim = model.Trim({.airspeed_mps = 60, .altitude_m = 1000});
  fw::State s = trim.state;
  fw::Inputs bad = trim.inputs;
  bad.elevator = std::nan("");
  model.Step(trim.inputs, 0.02, s);
  try {
    model.Step(bad, 0.02, s);
    FAIL() << "no error";
  } catch (const fw::NonFiniteStateError& e) {
    EXPECT_NEAR(e.time_s, 0.04, 1e-12);
    EXPECT_NE(std::string(e.what()).find("airplane state '"), std::string::npos) << e.what();
  }
}

TEST(FixedwingModel, ConfigurationErrorsNameTheField) {
  fw::Config c = mc::LoadAirplaneFile(kData + "c172_class.toml");
  c.mass_kg = 0;
  try {
    fw::AirplaneModel m(c);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("mass_kg must be positive"), std::string::npos) << e.what();
  }
  c = mc::LoadAirplaneFile(kData + "c172_class.toml");
  c.engines.resize(5, c.engines[0]);
  EXPECT_THROW(fw::AirplaneModel{c}, std::invalid_argument);
}
