// Navaids: DME range against GeographicLib, line-of-sight and range cut-offs, station switching,
// MLS angles against hand-computed cases, range difference against great-circle distances,
// correlated-error statistics, Omega cycle, configuration errors.
#include <gtest/gtest.h>

#include <GeographicLib/Geocentric.hpp>
#include <GeographicLib/Geodesic.hpp>
#include <GeographicLib/LocalCartesian.hpp>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <vector>

#include "avfed/models/navaid.hpp"
#include "avfed/model_config/navaid_config.hpp"
#include "config_text.hpp"
#include "stats.hpp"

using namespace avfed::models;
using namespace avfed::models::navaid;
using avfed::fedkit::ScenarioError;
using avfed::model_config::ReadDmeConfig;
using avfed::model_config::ReadMlsConfig;
using avfed::model_config::ReadNavaidModules;
using avfed::model_config::ReadRangeDifferenceConfig;

namespace {
// `text` (top-level keys and inline tables) as the table `table`, read by `read`.
template <class Read>
auto ReadAs(const std::string& text, const std::string& table, Read read) {
  return avfed::test::ReadChecked("[" + table + "]\n" + text, table, read);
}
// A navaid section whose module tables are written [name] in `text`.
std::vector<NavaidModuleConfig> Modules(const std::string& text) {
  std::string section;
  bool line_start = true;
  for (char ch : text) {
    section += ch;
    if (ch == '[' && line_start) section += "navaid.";
    line_start = ch == '\n' || (line_start && (ch == ' ' || ch == '\t'));
  }
  return avfed::test::ReadChecked(section, "navaid", ReadNavaidModules);
}
}  // namespace

namespace {
constexpr double kDeg = std::numbers::pi / 180.0;
const GeographicLib::Geocentric kSphere(kEarthRadiusM, 0.0);
const GeographicLib::Geodesic kGeodesic(kEarthRadiusM, 0.0);

GeoPoint Deg(double lat, double lon, double h) { return {lat * kDeg, lon * kDeg, h}; }
NavaidInputs At(const GeoPoint& p) {
  NavaidInputs in;
  in.lat_rad = p.lat_rad;
  in.lon_rad = p.lon_rad;
  in.z_m = -p.height_m;
  in.desired_lat_rad = p.lat_rad;
  in.desired_lon_rad = p.lon_rad;
  in.desired_z_m = -p.height_m;
  return in;
}
double ReferenceRange(double lat1, double lon1, double h1, double lat2, double lon2, double h2) {
  double x1, y1, z1, x2, y2, z2;
  kSphere.Forward(lat1, lon1, h1, x1, y1, z1);
  kSphere.Forward(lat2, lon2, h2, x2, y2, z2);
  return std::hypot(x1 - x2, y1 - y2, z1 - z2);
}
DmeStation Station(double lat, double lon, double h, double start = 0, double end = kForever) {
  DmeStation s;
  s.position = s.estimated = Deg(lat, lon, h);
  s.start_s = start;
  s.end_s = end;
  return s;
}
}  // namespace

TEST(Dme, RangeMatchesGeographicLibAtSeveralGeometries) {
  struct Case {
    double slat, slon, sh, azi, dist, h;
  };
  const std::vector<Case> cases = {
      {40.64, -74.067, 10, 0, 1000, 300},      {40.64, -74.067, 10, 45, 25000, 1500},
      {40.64, -74.067, 10, 137, 120000, 3000}, {40.64, -74.067, 10, 260, 180000, 6000},
      {-33.9, 151.2, 50, 300, 90000, 2500},    {0.0, 179.9, 0, 90, 60000, 1200},  // across 180
      {89.5, 10.0, 0, 170, 150000, 5000},      {10.0, -5.0, 500, 10, 40000, 400}};
  double worst = 0;
  for (const auto& c : cases) {
    double lat2, lon2;
    kGeodesic.Direct(c.slat, c.slon, c.azi, c.dist, lat2, lon2);
    DmeConfig cfg;
    cfg.max_range_m = 1e7;
    cfg.stations = {Station(c.slat, c.slon, c.sh)};
    DmeModel m(cfg, {1, "dme"});
    auto s = m.InitialState();
    const auto out = m.Step(At(Deg(lat2, lon2, c.h)), 0, 1, s);
    const double ref = ReferenceRange(c.slat, c.slon, c.sh, lat2, lon2, c.h);
    ASSERT_TRUE(out.channels[0].valid) << c.dist;
    EXPECT_NEAR(out.channels[0].range_m, ref, 1e-6) << c.dist;
    worst = std::max(worst, std::abs(out.channels[0].range_m - ref));
  }
  std::printf("DME vs GeographicLib::Geocentric (sphere): max |difference| = %.3g m\n", worst);
}

TEST(Dme, LineOfSightCutOffAtTheGeometricHorizon) {
  const double re = kEarthRadiusM;
  for (double hs : {0.0, 150.0}) {
    for (double ha : {300.0, 3000.0}) {
      const double theta = std::acos(re / (re + hs)) + std::acos(re / (re + ha));
      DmeConfig cfg;
      cfg.stations = {Station(0, 0, hs)};
      DmeModel m(cfg, {1, "dme"});
      auto s = m.InitialState();
      const auto in = m.Step(At({0, theta * (1 - 1e-9), ha}), 0, 1, s);
      const auto out = m.Step(At({0, theta * (1 + 1e-9), ha}), 1, 1, s);
      EXPECT_TRUE(in.channels[0].valid) << hs << " " << ha;
      EXPECT_FALSE(out.channels[0].valid) << hs << " " << ha;
      EXPECT_EQ(out.channels[0].last_valid_time_s, 0.0);
      // Exactly at the horizon the slant range is the tangent length sqrt(r^2 - Re^2) (+ station's).
      const double tangent = std::sqrt((re + ha) * (re + ha) - re * re) + std::sqrt((re + hs) * (re + hs) - re * re);
      EXPECT_NEAR(in.channels[0].range_m, tangent, 1e-3);
    }
  }
}

TEST(Dme, MaximumRangeCutOffIsSettable) {
  DmeConfig cfg;
  cfg.stations = {Station(40.0, -74.0, 0)};
  DmeModel m(cfg, {1, "dme"});
  auto s = m.InitialState();
  // High aircraft (15 km) so that line of sight holds beyond 370 km; place by slant range.
  auto at_range = [&](double r) {
    double lo = 0, hi = 5.0 * kDeg;
    for (int i = 0; i < 200; ++i) {
      const double mid = 0.5 * (lo + hi);
      (SlantRange(cfg.stations[0].position, {40.0 * kDeg, -74.0 * kDeg + mid, 15000}, kEarthRadiusM) < r ? lo : hi) =
          mid;
    }
    return At({40.0 * kDeg, -74.0 * kDeg + lo, 15000});
  };
  EXPECT_TRUE(m.Step(at_range(369999.0), 0, 1, s).channels[0].valid);
  EXPECT_FALSE(m.Step(at_range(370001.0), 1, 1, s).channels[0].valid);
  cfg.max_range_m = 400000;
  DmeModel m2(cfg, {1, "dme"});
  auto s2 = m2.InitialState();
  EXPECT_TRUE(m2.Step(at_range(370001.0), 1, 1, s2).channels[0].valid);
}

TEST(Dme, StationSwitchingByStartAndEndTimeAndValidityFlags) {
  DmeConfig cfg;
  cfg.model = NavaidModel::kWithNominal;
  cfg.stations = {Station(40.6, -74.0, 0, 0, 100), Station(40.7, -74.1, 0), Station(40.5, -73.9, 0, 50, 150),
                  Station(40.8, -74.2, 0, 101, 200), Station(10.0, 10.0, 0, 160, 300)};  // last: never in sight
  DmeModel m(cfg, {3, "dme"});
  auto s = m.InitialState();
  const auto in = At(Deg(40.64, -74.05, 400));
  auto ids = [](const DmeOutput& o) {
    return std::array<int, 3>{o.channels[0].station_index, o.channels[1].station_index, o.channels[2].station_index};
  };
  EXPECT_EQ(ids(m.Step(in, 10, 1, s)), (std::array<int, 3>{0, 1, -1}));
  EXPECT_EQ(ids(m.Step(in, 60, 1, s)), (std::array<int, 3>{0, 1, 2}));
  EXPECT_EQ(ids(m.Step(in, 100, 1, s)), (std::array<int, 3>{0, 1, 2}));
  EXPECT_EQ(ids(m.Step(in, 120, 1, s)), (std::array<int, 3>{1, 2, 3}));
  const auto o = m.Step(in, 170, 1, s);
  EXPECT_EQ(ids(o), (std::array<int, 3>{1, 3, 4}));
  EXPECT_TRUE(o.channels[0].valid);
  EXPECT_TRUE(o.channels[1].valid);
  EXPECT_FALSE(o.channels[2].valid);  // beyond range and line of sight
  EXPECT_EQ(o.channels[2].range_m, 0.0);
  EXPECT_EQ(o.channels[2].last_valid_time_s, -1.0);
  EXPECT_EQ(o.channels[0].last_valid_time_s, 170.0);
  EXPECT_EQ(o.channels[0].range_m, o.channels[0].nominal_range_m);  // estimated = actual, desired = actual
  // Station 2 stopped at 150: its last valid time stays 120 in the State.
  EXPECT_EQ(s.last_valid_time_s[2], 120.0);
}

TEST(Dme, NominalRangeUsesEstimatedStationAndDesiredPosition) {
  DmeConfig cfg;
  cfg.model = NavaidModel::kWithNominal;
  DmeStation st = Station(40.6, -74.0, 20);
  st.estimated = Deg(40.601, -74.002, 25);
  cfg.stations = {st};
  DmeModel m(cfg, {1, "dme"});
  auto s = m.InitialState();
  NavaidInputs in = At(Deg(40.64, -74.05, 400));
  in.desired_lat_rad = 40.65 * kDeg;
  in.desired_lon_rad = -74.04 * kDeg;
  in.desired_z_m = -350;
  const auto o = m.Step(in, 0, 1, s).channels[0];
  EXPECT_NEAR(o.range_m, ReferenceRange(40.6, -74.0, 20, 40.64, -74.05, 400), 1e-6);
  EXPECT_NEAR(o.nominal_range_m, ReferenceRange(40.601, -74.002, 25, 40.65, -74.04, 350), 1e-6);
}

TEST(Dme, BiasConstantPerStationAndNoiseStatistics) {
  DmeConfig cfg;
  cfg.stations = {Station(40.6, -74.0, 0), Station(40.7, -74.1, 0)};
  cfg.stations[0].bias_sigma_m = 30;
  cfg.stations[1].noise_sigma_m = 15;
  DmeModel m(cfg, {21, "dme"});
  auto s = m.InitialState();
  const auto in = At(Deg(40.64, -74.05, 400));
  const double r0 = SlantRange(cfg.stations[0].position, Aircraft(in), kEarthRadiusM);
  const double r1 = SlantRange(cfg.stations[1].position, Aircraft(in), kEarthRadiusM);
  const std::size_t n = 100000;
  std::vector<double> e;
  const double b = m.Step(in, 0, 1, s).channels[0].range_m - r0;
  EXPECT_NE(b, 0.0);
  for (std::size_t i = 1; i < n; ++i) {
    const auto o = m.Step(in, static_cast<double>(i), 1, s);
    ASSERT_EQ(o.channels[0].range_m - r0, b);
    e.push_back(o.channels[1].range_m - r1);
  }
  const auto mo = avfed::testing::MomentsOf(e);
  EXPECT_NEAR(mo.mean, 0, avfed::testing::MeanTol(15, n));
  EXPECT_NEAR(mo.sigma, 15, avfed::testing::SigmaTol(15, n));
  DmeModel other(cfg, {22, "dme"});
  EXPECT_NE(other.InitialState().bias_m[0], s.bias_m[0]);
}

TEST(Dme, BadInputNamesTheKey) {
  auto expect_error = [](const char* text, const std::string& key) {
    try {
      ReadAs((text), "navaid.dme", ReadDmeConfig);
      ADD_FAILURE() << "no error for " << key;
    } catch (const ScenarioError& e) {
      EXPECT_NE(std::string(e.what()).find(key), std::string::npos) << e.what();
    }
  };
  expect_error("model = \"actual\"", "navaid.dme.stations");
  expect_error("stations = []", "navaid.dme.stations");
  std::string eleven = "stations = [";
  for (int i = 0; i < 11; ++i)
    eleven += "{lat_deg = 40, lon_deg = -74, start_s = " + std::to_string(10 * i) +
              ", end_s = " + std::to_string(10 * i + 5) + "},";
  expect_error((eleven + "]").c_str(), "navaid.dme.stations");
  expect_error(
      "stations = [{lat_deg=1, lon_deg=1},{lat_deg=2, lon_deg=1},{lat_deg=3, lon_deg=1},{lat_deg=4, lon_deg=1, "
      "start_s=5}]",
      "navaid.dme.stations");
  expect_error("noise_sigma_m = -1\nstations = [{lat_deg=1, lon_deg=1}]", "navaid.dme.noise_sigma_m");
  expect_error("stations = [{lat_deg=1, lon_deg=1, bias_sigma_m=-2}]", "navaid.dme.stations[0].bias_sigma_m");
  expect_error("model = \"tacan\"\nstations = [{lat_deg=1, lon_deg=1}]", "navaid.dme.model");
  expect_error("stations = [{lat_deg=1}]", "navaid.dme.stations[0].lat_deg");
  const auto ok = ReadAs((R"(
      model = "with_nominal"
      max_range_m = 300000
      noise_sigma_m = 5
      stations = [{name = "JFK", lat_deg = 40.63, lon_deg = -73.77, alt_m = 4, end_s = 100},
                  {lat_deg = 40.7, lon_deg = -74.1, est_lat_deg = 40.71, start_s = 50}])"),
                         "navaid.dme", ReadDmeConfig);
  EXPECT_EQ(ok.stations.size(), 2u);
  EXPECT_EQ(ok.stations[0].name, "JFK");
  EXPECT_EQ(ok.stations[1].noise_sigma_m, 5.0);
  EXPECT_DOUBLE_EQ(ok.stations[1].estimated.lat_rad, 40.71 * kDeg);
  EXPECT_EQ(ok.stations[1].estimated.lon_rad, ok.stations[1].position.lon_rad);
  EXPECT_EQ(ok.model, NavaidModel::kWithNominal);
}

// ------------------------------------------------------------------------------------- MLS
namespace {
struct MlsFixture {
  MlsConfig cfg;
  GeographicLib::LocalCartesian local;
  MlsFixture(double centerline_deg, std::array<double, 3> offset) : local(40.777, -73.872, 6.0, kSphere) {
    cfg.station.azimuth_antenna = cfg.station.estimated_azimuth_antenna = Deg(40.777, -73.872, 6.0);
    cfg.station.centerline_rad = centerline_deg * kDeg;
    cfg.station.elevation_offset_m = offset;
  }
  // Aircraft at (forward, right, up) metres in the azimuth antenna's centerline frame.
  NavaidInputs At(double f, double r, double u) const {
    const double c = std::cos(cfg.station.centerline_rad), s = std::sin(cfg.station.centerline_rad);
    const double north = c * f - s * r, east = s * f + c * r;
    double lat, lon, h;
    local.Reverse(east, north, u, lat, lon, h);
    return ::At(Deg(lat, lon, h));
  }
};
}  // namespace

TEST(Mls, AnglesMatchHandComputedCasesOnAllFourSidesOfTheCenterline) {
  MlsFixture fx(31.0, {2500.0, 120.0, 3.0});
  MlsModel m(fx.cfg, {1, "mls"});
  auto s = m.InitialState();
  struct Case {
    double f, r, u;
  };
  for (const Case c : {Case{10000, 2000, 1200}, Case{10000, -2000, 1200}, Case{9000, 1500, 400}, Case{9000, -1500, 400},
                       Case{20000, 100, 2000}, Case{4000, -3000, 600}}) {
    const auto o = m.Step(fx.At(c.f, c.r, c.u), 0, 1, s);
    // Hand computation: conical azimuth asin(r / R) from the azimuth antenna; conical elevation
    // asin((u - u_e) / R_e) from the elevation antenna at (2500, 120, 3).
    const double range = std::sqrt(c.f * c.f + c.r * c.r + c.u * c.u);
    const double re = std::sqrt((c.f - 2500) * (c.f - 2500) + (c.r - 120) * (c.r - 120) + (c.u - 3) * (c.u - 3));
    ASSERT_TRUE(o.valid) << c.f << " " << c.r;
    EXPECT_NEAR(o.azimuth_rad, std::asin(c.r / range), 1e-10);
    EXPECT_NEAR(o.elevation_rad, std::asin((c.u - 3) / re), 1e-10);
    EXPECT_NEAR(o.range_m, range, 1e-5);
    EXPECT_EQ(o.azimuth_rad > 0, c.r > 0);
  }
  // One case spelled out: (10 km, 2 km right, 1.2 km up): R = 10268.398 m, az = asin(2000 / R) = 11.2314 deg;
  const auto o = m.Step(fx.At(10000, 2000, 1200), 0, 1, s);
  EXPECT_NEAR(o.azimuth_rad / kDeg, 11.231425, 1e-5);
  EXPECT_NEAR(o.elevation_rad / kDeg, 8.800126, 1e-5);  // R_e = |(7500, 1880, 1197)| = 7824.143, asin(1197 / R_e)
}

TEST(Mls, CoverageLimitsAreEnforcedAndSettable) {
  MlsFixture fx(-95.0, {0, 0, 0});
  MlsModel m(fx.cfg, {1, "mls"});
  auto s = m.InitialState();
  auto polar = [&](double az_deg, double el_deg, double r) {
    const double az = az_deg * kDeg, el = el_deg * kDeg;
    // Conical angles: right = R sin(az), up = R sin(el), forward from the norm.
    const double right = r * std::sin(az), up = r * std::sin(el);
    return fx.At(std::sqrt(r * r - right * right - up * up), right, up);
  };
  const double eps = 1e-6;
  EXPECT_TRUE(m.Step(polar(60 - eps, 5, 10000), 0, 1, s).valid);
  EXPECT_FALSE(m.Step(polar(60 + eps, 5, 10000), 0, 1, s).valid);
  EXPECT_TRUE(m.Step(polar(-60 + eps, 5, 10000), 0, 1, s).valid);
  EXPECT_FALSE(m.Step(polar(-60 - eps, 5, 10000), 0, 1, s).valid);
  EXPECT_TRUE(m.Step(polar(10, 1 + eps, 10000), 0, 1, s).valid);
  EXPECT_FALSE(m.Step(polar(10, 1 - eps, 10000), 0, 1, s).valid);
  EXPECT_TRUE(m.Step(polar(-10, 20 - eps, 10000), 0, 1, s).valid);
  EXPECT_FALSE(m.Step(polar(-10, 20 + eps, 10000), 0, 1, s).valid);
  EXPECT_TRUE(m.Step(polar(0, 3, 55599), 0, 1, s).valid);
  EXPECT_FALSE(m.Step(polar(0, 3, 55601), 0, 1, s).valid);
  EXPECT_FALSE(m.Step(fx.At(-5000, 100, 500), 0, 1, s).valid);  // behind the azimuth antenna
  MlsConfig wide = fx.cfg;
  wide.azimuth_limit_rad = 40 * kDeg;
  wide.elevation_min_rad = 2 * kDeg;
  wide.elevation_max_rad = 30 * kDeg;
  wide.max_range_m = 80000;
  wide.start_s = 10;
  wide.end_s = 20;
  MlsModel w(wide, {1, "mls"});
  auto sw = w.InitialState();
  EXPECT_FALSE(w.Step(polar(0, 5, 10000), 5, 1, sw).valid);  // before start
  EXPECT_TRUE(w.Step(polar(39, 5, 10000), 10, 1, sw).valid);
  EXPECT_FALSE(w.Step(polar(41, 5, 10000), 11, 1, sw).valid);
  EXPECT_FALSE(w.Step(polar(0, 1.5, 10000), 12, 1, sw).valid);
  const auto last = w.Step(polar(0, 25, 70000), 13, 1, sw);
  EXPECT_TRUE(last.valid);
  EXPECT_FALSE(w.Step(polar(0, 5, 10000), 21, 1, sw).valid);  // after end
  EXPECT_EQ(sw.last_valid_time_s, 13.0);
}

TEST(Mls, ErrorsAndNominalAnglesAndBadInput) {
  MlsFixture fx(0.0, {0, 0, 0});
  fx.cfg.model = NavaidModel::kWithNominal;
  fx.cfg.azimuth_bias_sigma_rad = 1e-3;
  fx.cfg.elevation_noise_sigma_rad = 2e-3;
  MlsModel m(fx.cfg, {4, "mls"});
  auto s = m.InitialState();
  const auto in = fx.At(8000, 500, 600);
  const double az = std::asin(500 / std::sqrt(64e6 + 25e4 + 36e4));
  std::vector<double> e;
  for (int i = 0; i < 20000; ++i) {
    const auto o = m.Step(in, i, 1, s);
    ASSERT_NEAR(o.azimuth_rad - az - s.azimuth_bias_rad, 0, 1e-12);
    EXPECT_NEAR(o.nominal_azimuth_rad, az, 1e-10);
    e.push_back(o.elevation_rad - o.nominal_elevation_rad);
  }
  EXPECT_NEAR(avfed::testing::MomentsOf(e).sigma, 2e-3, avfed::testing::SigmaTol(2e-3, e.size()));
  try {
    ReadAs(("model = \"actual\""), "navaid.mls", ReadMlsConfig);
    ADD_FAILURE();
  } catch (const ScenarioError& ex) {
    EXPECT_NE(std::string(ex.what()).find("navaid.mls.station"), std::string::npos) << ex.what();
  }
  EXPECT_THROW(ReadAs(("azimuth_noise_sigma_rad = -1\nstation = {lat_deg=1, lon_deg=2}"), "navaid.mls", ReadMlsConfig),
               ScenarioError);
  const auto c = ReadAs(("azimuth_limit_deg = 40\nstation = {lat_deg=40.7, lon_deg=-73.9, centerline_deg = 220, "
                         "elevation_offset_m = [2500, 120, 3]}"),
                        "navaid.mls", ReadMlsConfig);
  EXPECT_DOUBLE_EQ(c.azimuth_limit_rad, 40 * kDeg);
  EXPECT_EQ(c.station.elevation_offset_m[1], 120.0);
}

// ---------------------------------------------------------------------- range difference
namespace {
RangeDifferenceConfig Omega() {
  RangeDifferenceConfig c;
  c.master.position = c.master.estimated = Deg(41.0, -66.0, 0);        // north-east of the route
  c.slaves[0].position = c.slaves[0].estimated = Deg(32.0, -64.8, 0);  // south
  c.slaves[1].position = c.slaves[1].estimated = Deg(46.8, -82.2, 0);  // north-west
  return c;
}
double GreatCircle(const GeoPoint& a, double lat, double lon) {
  double s12;
  kGeodesic.Inverse(a.lat_rad / kDeg, a.lon_rad / kDeg, lat, lon, s12);
  return s12;
}
}  // namespace

TEST(RangeDifference, MatchesGreatCircleDistances) {
  const auto c = Omega();
  RangeDifferenceModel m(c, {1, "rd"});
  auto s = m.InitialState();
  double worst = 0;
  for (auto [lat, lon] :
       {std::pair{40.64, -74.067}, {40.66, -74.025}, {35.0, -70.0}, {45.0, -60.0}, {41.0, -66.0001}}) {
    const auto o = m.Step(At(Deg(lat, lon, 500)), 0, 1, s);
    for (int i = 0; i < 2; ++i) {
      const double ref = GreatCircle(c.master.position, lat, lon) - GreatCircle(c.slaves[i].position, lat, lon);
      ASSERT_TRUE(o.valid[i]);
      EXPECT_NEAR(o.delta_range_m[i], ref, 1e-6);
      worst = std::max(worst, std::abs(o.delta_range_m[i] - ref));
    }
  }
  std::printf("Range difference vs GeographicLib::Geodesic (sphere): max |difference| = %.3g m\n", worst);
}

TEST(RangeDifference, CorrelatedErrorHasItsVarianceAndAutocorrelationTime) {
  auto c = Omega();
  c.correlated_sigma_m = 100.0;
  c.correlated_tau_s = 2.0;
  RangeDifferenceModel m(c, {8, "omega"});
  auto s = m.InitialState();
  const auto in = At(Deg(40.64, -74.067, 400));
  RangeDifferenceModel exact(Omega(), {8, "omega"});
  auto se = exact.InitialState();
  const double truth = exact.Step(in, 0, 0, se).delta_range_m[0];
  const std::size_t n = 1000000;
  const double dt = 0.1;
  std::vector<double> x(n);
  for (std::size_t k = 0; k < n; ++k) x[k] = m.Step(in, static_cast<double>(k) * dt, dt, s).delta_range_m[0] - truth;
  const auto mo = avfed::testing::MomentsOf(x);
  auto autocorr = [&](std::size_t lag) {
    double acc = 0;
    for (std::size_t k = 0; k + lag < n; ++k) acc += (x[k] - mo.mean) * (x[k + lag] - mo.mean);
    return acc / static_cast<double>(n - lag) / (mo.sigma * mo.sigma);
  };
  const double rho1 = autocorr(1);
  const double tau = -dt / std::log(rho1);
  const double rho_tau = autocorr(20);  // lag = tau
  std::printf("Correlated error: sigma %.2f m (100), tau from lag-1 autocorrelation %.3f s (2), rho(tau) %.4f (%.4f)\n",
              mo.sigma, tau, rho_tau, std::exp(-1.0));
  EXPECT_NEAR(mo.sigma, 100.0, 3.0);
  EXPECT_NEAR(tau, 2.0, 0.06);
  EXPECT_NEAR(rho_tau, std::exp(-1.0), 0.03);
  // White-noise strength of the continuous model: Q = 2 sigma^2 / tau (memo eq. (9)) = the
  // increment variance per unit time for small dt: var(x[k+1] - phi x[k]) / dt -> Q.
  double inc = 0;
  const double phi = std::exp(-dt / 2.0);
  for (std::size_t k = 0; k + 1 < n; ++k) inc += (x[k + 1] - phi * x[k]) * (x[k + 1] - phi * x[k]);
  inc /= static_cast<double>(n - 1);
  const double q = 2 * 100.0 * 100.0 / 2.0;
  EXPECT_NEAR(inc, 1e4 * (1 - phi * phi), 0.01 * 1e4 * (1 - phi * phi));
  EXPECT_NEAR(inc / dt, q, 0.05 * q);
}

TEST(RangeDifference, OmegaCycleTimeLagsValidityAndWindow) {
  auto c = Omega();
  c.cycle_s = 10;
  c.slave_lag_s = {3.0, 6.5};
  c.start_s = 100;
  c.end_s = 150;
  c.model = NavaidModel::kWithNominal;
  RangeDifferenceModel m(c, {2, "omega"});
  auto s = m.InitialState();
  std::vector<double> up0, up1;
  double held0 = 0;
  for (int k = 0; k <= 320; ++k) {
    const double t = 90.0 + 0.25 * k;  // 4 Hz calls, moving aircraft
    const auto o = m.Step(At(Deg(40.64 + 1e-4 * k, -74.067, 400)), t, 0.25, s);
    if (t < 100 || t > 150) {
      EXPECT_FALSE(o.valid[0]);
      EXPECT_FALSE(o.valid[1]);
      continue;
    }
    if (t < 103) {
      EXPECT_FALSE(o.valid[0]) << t;
    }
    if (o.updated[0]) {
      up0.push_back(t);
      held0 = o.delta_range_m[0];
    }
    if (o.updated[1]) up1.push_back(t);
    if (o.valid[0]) {
      EXPECT_EQ(o.delta_range_m[0], held0);  // held between transmissions
      EXPECT_EQ(o.last_valid_time_s[0], up0.back());
      EXPECT_EQ(o.nominal_delta_range_m[0], o.delta_range_m[0]);
    }
  }
  EXPECT_EQ(up0, (std::vector<double>{103, 113, 123, 133, 143}));
  EXPECT_EQ(up1, (std::vector<double>{106.5, 116.5, 126.5, 136.5, 146.5}));
}

TEST(RangeDifference, BadInputNamesTheKey) {
  auto expect_error = [](const char* text, const std::string& key) {
    try {
      ReadAs((text), "navaid.omega", ReadRangeDifferenceConfig);
      ADD_FAILURE() << "no error for " << key;
    } catch (const ScenarioError& e) {
      EXPECT_NE(std::string(e.what()).find(key), std::string::npos) << e.what();
    }
  };
  const std::string stations =
      "master = {lat_deg = 41, lon_deg = -66}\nslaves = [{lat_deg = 32, lon_deg = -64.8}, {lat_deg = 46.8, lon_deg = "
      "-82.2}]\n";
  expect_error("slaves = []", "navaid.omega.master");
  expect_error("master = {lat_deg = 41, lon_deg = -66}\nslaves = [{lat_deg = 32, lon_deg = -64.8}]",
               "navaid.omega.slaves");
  expect_error((stations + "correlated_sigma_m = -3").c_str(), "navaid.omega.correlated_sigma_m");
  expect_error((stations + "correlated_sigma_m = 3").c_str(), "navaid.omega.correlated_tau_s");
  expect_error((stations + "model = \"decca\"").c_str(), "navaid.omega.model");
  expect_error((stations + "cycle_s = 10\nslave_lag_s = [3, 12]").c_str(), "navaid.omega.slave_lag_s");
  const auto ok =
      ReadAs((stations + "cycle_s = 10\nslave_lag_s = [3, 6]\ncorrelated_sigma_m = 300\ncorrelated_tau_s = 600"),
             "navaid.omega", ReadRangeDifferenceConfig);
  EXPECT_EQ(ok.cycle_s, 10.0);
  EXPECT_EQ(ok.slave_lag_s[1], 6.0);
  EXPECT_DOUBLE_EQ(ok.slaves[1].position.lon_rad, -82.2 * kDeg);
}

TEST(Navaids, ModuleSectionLoadsAnyCombinationUpToNine) {
  const auto mods = Modules((R"(
      [dme_a]
      kind = "dme"
      stations = [{lat_deg = 40.6, lon_deg = -74.0}]
      [mls_jfk]
      kind = "mls"
      model = "with_nominal"
      station = {lat_deg = 40.63, lon_deg = -73.77, centerline_deg = 310}
      [loran]
      kind = "range_difference"
      master = {lat_deg = 41, lon_deg = -66}
      slaves = [{lat_deg = 32, lon_deg = -64.8}, {lat_deg = 46.8, lon_deg = -82.2}])"));
  ASSERT_EQ(mods.size(), 3u);
  EXPECT_TRUE(std::holds_alternative<DmeConfig>(mods[0].config) || std::holds_alternative<DmeConfig>(mods[1].config) ||
              std::holds_alternative<DmeConfig>(mods[2].config));
  try {
    Modules(("[x]\nkind = \"vor\""));
    ADD_FAILURE();
  } catch (const ScenarioError& e) {
    EXPECT_NE(std::string(e.what()).find("navaid.x.kind"), std::string::npos) << e.what();
  }
  std::string ten;
  for (int i = 0; i < 10; ++i)
    ten += "[d" + std::to_string(i) + "]\nkind = \"dme\"\nstations = [{lat_deg = 1, lon_deg = 2}]\n";
  EXPECT_THROW(Modules((ten)), ScenarioError);
  try {
    Modules(("[d]\nkind = \"dme\""));
    ADD_FAILURE();
  } catch (const ScenarioError& e) {
    EXPECT_NE(std::string(e.what()).find("navaid.d.stations"), std::string::npos) << e.what();
  }
}
