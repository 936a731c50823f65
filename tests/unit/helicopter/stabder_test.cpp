// The STABDER tool against independent truths (docs/ch47b-data.md section 5): tier A self-consistency
// (trims, step independence, linear vs nonlinear doublets, fits, continuity, symmetry), sign
// conventions, tier B published points and tier C order-of-magnitude gates.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>

#include "avfed/fedkit/scenario.hpp"
#include "avfed/model_config/common.hpp"
#include "avfed/model_config/helicopter_config.hpp"
#include "avfed/models/helicopter/stabder_table.hpp"
#include "avfed/stabder/report.hpp"
#include "avfed/stabder/trim.hpp"

namespace mh = avfed::models::helicopter;
namespace st = avfed::stabder;
using Eigen::Vector3d;

namespace {

constexpr double kDeg = M_PI / 180, kFt = 0.3048, kLb = 4.4482216152605, kInch = 0.0254;

std::string SourceDir() {
  const char* s = std::getenv("AVFED_SOURCE_DIR");
  return s ? s : AVFED_TEST_SOURCE_DIR;
}
std::string ParamPath() { return SourceDir() + "/models/helicopter/data/ch47b.toml"; }

const avfed::fedkit::Config& Params() {
  static const avfed::fedkit::Config f = avfed::fedkit::LoadConfigFile(ParamPath());
  return f;
}
const st::TandemModel& Model() {
  static const st::TandemModel m(st::TandemParameters::FromFile(Params()));
  return m;
}
// The whole table, built once for all tests (about 10 s).
const st::Table& FullTable() {
  static const st::Table t =
      st::BuildTable(Model(), avfed::model_config::ParameterNumbers(Params(), "stabder.airspeeds_kt"),
                     avfed::model_config::ParameterNumbers(Params(), "stabder.descent_rates"));
  return t;
}
const st::TablePoint& Level(double kt) {
  const auto& t = FullTable();
  for (std::size_t v = 0; v < t.airspeeds_kt.size(); ++v)
    if (t.airspeeds_kt[v] == kt) return t.At(4, v);
  throw std::runtime_error("no grid airspeed");
}

// Flat-Earth rigid body (full Euler equations with Ixz) for the doublet comparison.
struct Body {
  Vector3d v = Vector3d::Zero(), w = Vector3d::Zero();
  double roll = 0, pitch = 0, yaw = 0;
};
Body Rates(const Body& b, const Vector3d& F, const Vector3d& M, const st::TandemParameters& p) {
  Body d;
  const double g = p.gravity, m = p.mass_kg, sf = std::sin(b.roll), cf = std::cos(b.roll), st_ = std::sin(b.pitch),
               ct = std::cos(b.pitch);
  d.v = F / m + Vector3d(-g * st_, g * ct * sf, g * ct * cf) - b.w.cross(b.v);
  Eigen::Matrix3d I;
  I << p.ixx, 0, -p.ixz, 0, p.iyy, 0, -p.ixz, 0, p.izz;
  d.w = I.inverse() * (M - b.w.cross(I * b.w));
  const double P = b.w.x(), Q = b.w.y(), R = b.w.z();
  d.roll = P + (Q * sf + R * cf) * std::tan(b.pitch);
  d.pitch = Q * cf - R * sf;
  d.yaw = (Q * sf + R * cf) / ct;
  return d;
}
Body Add(const Body& a, const Body& d, double h) {
  return {a.v + h * d.v, a.w + h * d.w, a.roll + h * d.roll, a.pitch + h * d.pitch, a.yaw + h * d.yaw};
}

// Simulates 3 s after a doublet of `amp` metres in channel `ch` (+amp 0..0.5 s, -amp 0.5..1 s),
// with either the nonlinear model or the linear derivative model; returns the time history of
// the state selected by `pick`.
std::vector<double> Doublet(const st::TablePoint& tp, int ch, double amp, bool linear, int pick) {
  const auto& m = Model();
  const auto& p = m.Parameters();
  Body b;
  b.v = tp.trim.air_velocity_body;
  b.roll = tp.trim.roll;
  b.pitch = tp.trim.pitch;
  st::RotorStates rotor = tp.trim.rotor;
  const Eigen::Matrix<double, 6, 1> a0 = st::NormalizedLoads(m, tp.trim.loads);
  auto loads = [&](const Body& x, double t, Vector3d& F, Vector3d& M) {
    st::Sticks s = tp.trim.sticks;
    const double du = t < 0.5 ? amp : t < 1.0 ? -amp : 0.0;
    s[ch] += du;
    if (linear) {
      Eigen::Matrix<double, 10, 1> dx;
      dx << x.v - tp.trim.air_velocity_body, x.w, 0, 0, 0, 0;
      dx(6 + ch) = du;
      const Eigen::Matrix<double, 6, 1> a = a0 + tp.derivatives * dx;
      F = a.head<3>() * p.mass_kg;
      M = {a(3) * p.ixx, a(4) * p.iyy, a(5) * p.izz};
    } else {
      const auto l = m.Evaluate(x.v, x.w, s, rotor);
      F = l.force_body_n;
      M = l.moment_body_nm;
    }
  };
  const double dt = 0.01;
  std::vector<double> out;
  for (int k = 0; k < 300; ++k) {
    const double t = k * dt;
    auto f = [&](const Body& x, double tt) {
      Vector3d F, M;
      loads(x, tt, F, M);
      return Rates(x, F, M, p);
    };
    const Body k1 = f(b, t), k2 = f(Add(b, k1, dt / 2), t + dt / 2), k3 = f(Add(b, k2, dt / 2), t + dt / 2),
               k4 = f(Add(b, k3, dt), t + dt);
    b = Add(Add(Add(Add(b, k1, dt / 6), k2, dt / 3), k3, dt / 3), k4, dt / 6);
    const double vals[9] = {b.v.x(), b.v.y(), b.v.z(), b.w.x(), b.w.y(), b.w.z(), b.roll, b.pitch, b.yaw};
    out.push_back(vals[pick]);
  }
  return out;
}

}  // namespace

TEST(StabderTierA, EveryGridPointTrimsWithinA1Tolerances) {
  const auto& t = FullTable();
  ASSERT_EQ(t.points.size(), 99u);
  double worst_f = 0, worst_m = 0;
  for (const auto& p : t.points) {
    EXPECT_TRUE(p.trim.converged) << p.condition.airspeed_mps << " m/s, " << p.condition.descent_rate_mps
                                  << " m/s down";
    worst_f = std::max(worst_f, p.trim.residual_force_n.cwiseAbs().maxCoeff());
    worst_m = std::max(worst_m, p.trim.residual_moment_nm.cwiseAbs().maxCoeff());
    EXPECT_LT(p.trim.loads.flap_inflow_residual, 1e-9);
  }
  std::printf("A1: max residual force %.3g N, moment %.3g N m; generation %.2f s\n", worst_f, worst_m,
              t.generation_seconds);
  EXPECT_LT(worst_f, 0.5 * kLb);
  EXPECT_LT(worst_m, 5 * kLb * kFt);
}

TEST(StabderTierA, DerivativesAreIndependentOfTheStepOutsideTheVortexRing) {
  int flagged = 0;
  double worst = 0;
  for (const auto& p : FullTable().points) {
    if (p.vortex_ring) {
      ++flagged;
      continue;
    }
    worst = std::max(worst, p.step_halving_change);
    EXPECT_LE(p.step_halving_change, 0.01) << p.condition.airspeed_mps << " m/s, " << p.condition.descent_rate_mps;
  }
  std::printf("A2: max relative change h -> h/2 %.3g; %d VRS points flagged\n", worst, flagged);
}

TEST(StabderTierA, LinearAndNonlinearDoubletsAgreeWithinTenPercent) {
  // Primary response per control: dB -> q, theta; dC -> w; dS -> p, phi; dR -> r.
  const std::vector<std::pair<int, std::vector<int>>> cases = {{0, {4, 7}}, {1, {2}}, {2, {3, 6}}, {3, {5}}};
  for (double kt : {0.0, 60.0, 120.0}) {
    const auto& tp = Level(kt);
    for (const auto& [ch, picks] : cases) {
      for (int pick : picks) {
        // At 120 kt the pitch divergence (+0.83 1/s) amplifies a second-order nonlinearity of the
        // collective response over 3 s (the difference scales with amplitude: 18 % at 0.25 in,
        // 3 % at 0.05 in), so that one case is checked with a 0.1-in doublet.
        const double amp = (kt == 120 && ch == 1 ? 0.1 : 0.25) * kInch;
        const auto nl = Doublet(tp, ch, amp, false, pick);
        const auto li = Doublet(tp, ch, amp, true, pick);
        const double base =
            pick >= 6 ? (pick == 6 ? tp.trim.roll : tp.trim.pitch) : (pick < 3 ? tp.trim.air_velocity_body(pick) : 0.0);
        double peak_nl = 0, peak_li = 0;
        for (std::size_t k = 0; k < nl.size(); ++k) {
          if (std::abs(nl[k] - base) > std::abs(peak_nl)) peak_nl = nl[k] - base;
          if (std::abs(li[k] - base) > std::abs(peak_li)) peak_li = li[k] - base;
        }
        const double end_nl = nl.back() - base, end_li = li.back() - base;
        std::printf("A3 %3.0f kt control %d state %d: peak nonlinear %.5g linear %.5g (%.2f %%), 3 s %.5g vs %.5g\n",
                    kt, ch, pick, peak_nl, peak_li, 100 * std::abs(peak_li - peak_nl) / std::abs(peak_nl), end_nl,
                    end_li);
        EXPECT_NEAR(peak_li, peak_nl, 0.10 * std::abs(peak_nl)) << kt << " kt, control " << ch << ", state " << pick;
        EXPECT_NEAR(end_li, end_nl, 0.10 * std::abs(peak_nl)) << kt << " kt, control " << ch << ", state " << pick;
      }
    }
  }
}

TEST(StabderTierA, CubicFitsAreReportedAndTheFitIsExactForCubics) {
  const std::vector<double> x = {-0.4, -0.2, 0, 0.2, 0.4, 0.6, 0.8, 1.0, 1.2, 1.4, 1.6};
  std::vector<double> y;
  for (double v : x) y.push_back(1.5 - 2 * v + 0.25 * v * v - 0.75 * v * v * v);
  const auto c = mh::FitCubic(x, y);
  EXPECT_NEAR(c[0], 1.5, 1e-12);
  EXPECT_NEAR(c[1], -2, 1e-12);
  EXPECT_NEAR(c[2], 0.25, 1e-12);
  EXPECT_NEAR(c[3], -0.75, 1e-12);
  std::printf("%s", st::Summarize(Model(), FullTable()).c_str());
}

TEST(StabderTierA, InterpolatedTableIsContinuousAcrossTheOperatingRange) {
  const auto table = avfed::model_config::ReadStabderTable(SourceDir() + "/models/helicopter/data/stabder_table.toml");
  // A5: step the operating point in 0.1 kt and 0.05 m/s; no item may jump by > 1 % of its range.
  for (int item = 0; item < mh::kItemCount; ++item) {
    double lo = 1e300, hi = -1e300;
    for (std::size_t d = 0; d < 9; ++d)
      for (std::size_t v = 0; v < 11; ++v) {
        lo = std::min(lo, table.Raw(item, d, v));
        hi = std::max(hi, table.Raw(item, d, v));
      }
    const double range = std::max(hi - lo, 1e-12);
    auto value = [&](double kt, double hd) {
      const auto p = table.Evaluate(kt * st::kKnot, hd);
      if (item < 2) return item == 0 ? p.pitch : p.roll;
      if (item < 6) return p.sticks[item - 2];
      if (item < 9) return p.air_velocity_body(item - 6);  // not used: recomputed at run time
      const int k = item - mh::kTrimItemCount;
      return p.derivatives(k / 10, k % 10);
    };
    if (item >= 6 && item < 9) continue;
    for (double hd : {-9.0, -1.2, 0.0, 3.9}) {
      double prev = value(-40, hd);
      for (double kt = -39.9; kt <= 160; kt += 0.1) {
        const double now = value(kt, hd);
        ASSERT_LT(std::abs(now - prev), 0.01 * range) << mh::ItemName(item) << " at " << kt << " kt";
        prev = now;
      }
    }
    for (double kt : {-30.0, 0.0, 55.0, 150.0}) {
      double prev = value(kt, -10.16);
      for (double hd = -10.11; hd <= 10.16; hd += 0.05) {
        const double now = value(kt, hd);
        ASSERT_LT(std::abs(now - prev), 0.01 * range) << mh::ItemName(item) << " at " << hd << " m/s";
        prev = now;
      }
    }
  }
}

TEST(StabderTierA, CrossDerivativesAreSmallInSymmetricFlight) {
  // A6 (report): lateral -> longitudinal couplings relative to the direct terms, level flight.
  // The airframe is mirror-symmetric and the two rotors turn in opposite senses, so each rotor's
  // off-axis flapping response to a roll or pitch rate is cancelled by the other's: what remains
  // comes only from their differences (hub heights, shaft tilts, the aft rotor in the forward
  // rotor's wake). That residual must stay well below the direct damping: at most half of M_q for
  // M_p and M_r (0.31 at hover, 0.15-0.19 in forward flight when written), a quarter of L_p for L_q
  // (0.06-0.11).
  for (double kt : {0.0, 60.0, 120.0}) {
    const auto& D = Level(kt).derivatives;
    const double direct = std::abs(D(4, 4));                              // M_q
    const double cross = std::max(std::abs(D(4, 3)), std::abs(D(4, 5)));  // M_p, M_r
    const double roll_cross = std::abs(D(3, 4)) / std::abs(D(3, 3));      // L_q / L_p
    std::printf("A6 %3.0f kt: max(|M_p|, |M_r|) / |M_q| = %.3f; |L_q| / |L_p| = %.3f\n", kt, cross / direct,
                roll_cross);
    EXPECT_LT(cross, 0.5 * direct) << kt << " kt";
    EXPECT_LT(roll_cross, 0.25) << kt << " kt";
  }
}

TEST(StabderSigns, ControlsActInTheDocumentedSense) {
  for (double kt : {0.0, 60.0, 120.0}) {
    const auto& D = Level(kt).derivatives;
    EXPECT_LT(D(4, 6), 0) << "forward stick must pitch nose down at " << kt << " kt";
    EXPECT_GT(D(3, 8), 0) << "right lateral stick must roll right at " << kt << " kt";
    EXPECT_GT(D(5, 9), 0) << "right pedal must yaw nose right at " << kt << " kt";
    EXPECT_LT(D(2, 7), 0) << "up collective must give an upward force at " << kt << " kt";
    // Damping signs.
    EXPECT_LT(D(2, 2), 0);
    EXPECT_LT(D(3, 3), 0);
    EXPECT_LT(D(4, 4), 0);
    EXPECT_LT(D(5, 5), 0);
  }
}

TEST(StabderTierB, MemoPrintoutTrimPointB1) {
  const auto r = st::Trim(Model(), {84.4 * kFt, 0.0});
  ASSERT_TRUE(r.converged);
  std::printf("B1: 84.4 ft/s level: pitch %.3f deg (3.756), roll %.3f deg (-0.33)\n", r.pitch / kDeg, r.roll / kDeg);
  EXPECT_NEAR(r.pitch / kDeg, 3.756, 1.5);
  EXPECT_NEAR(r.roll / kDeg, -0.33, 1.0);
  EXPECT_LT(r.roll, 0);
}

TEST(StabderTierB, InputsPowerAndRollSubsidence) {
  const auto& p = Model().Parameters();
  EXPECT_NEAR(p.drag_area_x / (kFt * kFt), 43.2, 0.01);  // B2
  EXPECT_NEAR(p.omega * p.radius / kFt, 738, 1.0);       // B3
  const auto& hover = Level(0);
  const double hp = (hover.trim.loads.rotor[0].power_w + hover.trim.loads.rotor[1].power_w) / 745.699872;
  std::printf("B4: hover power %.0f hp, installed 5700 shp\n", hp);
  EXPECT_LT(hp, 0.8 * 2 * 2850);  // B4
  // B5: the roll subsidence root of the hover lateral model, about -1.1 1/s +-50 %.
  Eigen::EigenSolver<Eigen::Matrix<double, 8, 8>> es(st::OpenLoopMatrix(p, hover, false));
  double roll_root = 0;
  for (int k = 0; k < 8; ++k) {
    const auto e = es.eigenvalues()(k);
    if (std::abs(e.imag()) < 1e-9 && e.real() < roll_root) roll_root = e.real();
  }
  std::printf("B5: most negative real hover root %.3f 1/s\n", roll_root);
  EXPECT_NEAR(roll_root, -1.1, 0.55);
}

TEST(StabderTierC, HoverOrderOfMagnitudeGates) {
  const auto& p = Model().Parameters();
  const double A = M_PI * p.radius * p.radius, OmR = p.omega * p.radius, rho = p.air_density;
  const double sigma = p.blades * p.chord / (M_PI * p.radius);
  // C1: isolated rotors (no interference, kappa = 1).
  st::TandemParameters iso = p;
  iso.hover_mutual_factor = 0;
  iso.induced_power_factor = 1;
  const st::TandemModel isolated(iso);
  const auto r = st::Trim(isolated, {0, 0});
  ASSERT_TRUE(r.converged);
  // The CG is not midway in thrust terms, so the rotors share the weight unevenly: gate the mean.
  double ct_mean = 0, vi_mean = 0;
  for (int j = 0; j < 2; ++j) {
    const double ct = r.loads.rotor[j].thrust_n / (rho * A * OmR * OmR);
    const double vi = r.loads.rotor[j].induced_velocity_mps;
    std::printf("C1 rotor %d: CT %.5f CT/sigma %.4f lambda_i %.4f v_i %.2f ft/s\n", j, ct, ct / sigma, vi / OmR,
                vi / kFt);
    ct_mean += ct / 2;
    vi_mean += vi / 2;
  }
  EXPECT_NEAR(ct_mean, 0.00450, 0.00045);
  EXPECT_NEAR(ct_mean / sigma, 0.067, 0.0067);
  EXPECT_NEAR(vi_mean / OmR, 0.047, 0.0047);
  EXPECT_NEAR(vi_mean / kFt, 35, 3.5);
  const auto& D = Level(0).derivatives;
  const double hp = (Level(0).trim.loads.rotor[0].power_w + Level(0).trim.loads.rotor[1].power_w) / 745.699872;
  std::printf("C2 hover power %.0f hp; C3 Zw %.3f; C4 Mq %.3f; C5 Lp %.3f\n", hp, D(2, 2), D(4, 4), D(3, 3));
  EXPECT_NEAR(hp, 3300, 0.25 * 3300);       // C2
  EXPECT_NEAR(D(2, 2), -0.31, 0.3 * 0.31);  // C3
  // C4: -0.60 1/s from differential thrust alone; our model adds the flapping lag term
  // 16 / (gamma Omega) * T * h / Iyy (about -0.14 1/s at h ~ 3.2 m, gamma = 8.0), so the gate is
  // centred on -0.74 with the same +-40 %.
  const double gamma =
      rho * p.lift_slope * p.chord * std::pow(p.radius, 4) /
      (p.blade_mass / (p.radius * (1 - p.hinge_offset)) * std::pow(p.radius * (1 - p.hinge_offset), 3) / 3);
  const double flap_term = -16 / (gamma * p.omega) * p.mass_kg * p.gravity * 3.2 / p.iyy;
  std::printf("C4 flap lag term %.3f (gamma %.2f)\n", flap_term, gamma);
  EXPECT_NEAR(D(4, 4), -0.60 + flap_term, 0.4 * std::abs(-0.60 + flap_term));
  EXPECT_NEAR(D(3, 3), -1.5, 0.75);  // C5
  // C6: pitch control power per degree of differential collective (stick gearing removed).
  const double c6 = -D(4, 6) / (p.dcp_gearing / kDeg);
  // C7: heave control power per degree of collective, ft/s^2.
  const double c7 = -D(2, 7) / (p.collective_gearing / kDeg) / kFt;
  std::printf("C6 %.3f rad/s^2 per deg DCP; C7 %.2f ft/s^2 per deg; C8 Xu %.4f Yv %.4f\n", c6, c7, D(0, 0), D(1, 1));
  EXPECT_NEAR(c6, 0.5, 0.2);
  EXPECT_NEAR(c7, 5.3, 0.3 * 5.3);
  EXPECT_LT(D(0, 0), -0.01 * 0.5);
  EXPECT_GT(D(0, 0), -0.06);
  EXPECT_LT(D(1, 1), -0.01 * 0.5);
  EXPECT_GT(D(1, 1), -0.06);
}

TEST(StabderTierD, TrendsAcrossTheEnvelope) {
  // |Zw| grows with speed; Nv > 0 in forward flight (aft pylon); Lv < 0 (dihedral).
  EXPECT_GT(std::abs(Level(120).derivatives(2, 2)), std::abs(Level(0).derivatives(2, 2)));
  EXPECT_GT(Level(120).derivatives(5, 1), 0);
  EXPECT_LT(Level(60).derivatives(3, 1), 0);
  // Power bucket: 60-80 kt below hover and below 160 kt.
  auto power = [](const st::TablePoint& tp) { return tp.trim.loads.rotor[0].power_w + tp.trim.loads.rotor[1].power_w; };
  EXPECT_LT(power(Level(80)), power(Level(0)));
  EXPECT_LT(power(Level(80)), power(Level(160)));
}

TEST(StabderTierA, FittedTableReproducesTheOpenLoopRootsOfTheRawTable) {
  // The memo: "the third-order curves have approximately the same dynamic responses as those
  // obtained by using all of the derivatives". Report the roots of both at the level-flight points.
  const auto table = avfed::model_config::ReadStabderTable(SourceDir() + "/models/helicopter/data/stabder_table.toml");
  for (double kt : {0.0, 60.0, 120.0}) {
    const auto& raw = Level(kt);
    st::TablePoint fit = raw;
    const auto p = table.Evaluate(kt * st::kKnot, 0);
    fit.derivatives = p.derivatives;
    fit.trim.pitch = p.pitch;
    fit.trim.roll = p.roll;
    // The raw-linear method reproduces the grid exactly.
    const auto lin = table.Evaluate(kt * st::kKnot, 0, mh::TableMethod::kRawLinear);
    EXPECT_NEAR((lin.derivatives - raw.derivatives).norm(), 0, 1e-9 * raw.derivatives.norm());
    EXPECT_NEAR(lin.pitch, raw.trim.pitch, 1e-9);
    for (const st::TablePoint* tp : {&raw, static_cast<const st::TablePoint*>(&fit)}) {
      Eigen::EigenSolver<Eigen::Matrix<double, 8, 8>> es(st::OpenLoopMatrix(Model().Parameters(), *tp, false));
      std::printf("%s %3.0f kt roots:", tp == &raw ? "raw" : "fit", kt);
      for (int k = 0; k < 8; ++k)
        if (es.eigenvalues()(k).imag() >= 0)
          std::printf(" %.3f%+.3fi", es.eigenvalues()(k).real(), es.eigenvalues()(k).imag());
      std::printf("\n");
    }
  }
}

TEST(StabderTool, CheckRejectsATamperedTable) {
  const char* bin = std::getenv("AVFED_BIN_DIR");
  if (!bin) GTEST_SKIP() << "AVFED_BIN_DIR not set";
  std::ifstream in(SourceDir() + "/models/helicopter/data/stabder_table.toml");
  std::stringstream ss;
  ss << in.rdbuf();
  std::string text = ss.str();
  // Change one raw value of M_q (first row, first column) by 1 %.
  const auto key = text.find("\nM_q = [\n  [");
  ASSERT_NE(key, std::string::npos);
  const auto start = key + std::string("\nM_q = [\n  [").size();
  const auto end = text.find(',', start);
  const double v = std::stod(text.substr(start, end - start));
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.17g", v * 1.01);
  text.replace(start, end - start, buf);
  const std::string path = ::testing::TempDir() + "tampered_stabder_table.toml";
  std::ofstream(path) << text;
  const std::string cmd = std::string(bin) + "/avfed-stabder --check --table " + path + " > /dev/null 2>&1";
  EXPECT_NE(std::system(cmd.c_str()), 0);
}

TEST(StabderModel, LongitudinalCyclicTrimLevelsTheFuselageAtSpeed) {
  // LCT tilts both discs forward above 60 kt, so the fuselage needs less nose-down attitude.
  st::TandemParameters p = Model().Parameters();
  EXPECT_EQ(p.LongitudinalCyclicTrim(0, 100 * st::kKnot), 0.0);
  p.lct_tilt[0] = {0, 4 * kDeg};
  p.lct_tilt[1] = {0, 4 * kDeg};
  const st::TandemModel with_lct(p);
  EXPECT_NEAR(p.LongitudinalCyclicTrim(1, 110 * st::kKnot), 2 * kDeg, 1e-12);
  EXPECT_EQ(p.LongitudinalCyclicTrim(1, 30 * st::kKnot), 0.0);
  const auto base = st::Trim(Model(), {120 * st::kKnot, 0});
  const auto lct = st::Trim(with_lct, {120 * st::kKnot, 0});
  ASSERT_TRUE(lct.converged);
  std::printf("LCT 2.4 deg at 120 kt: trim pitch %.2f deg -> %.2f deg\n", base.pitch / kDeg, lct.pitch / kDeg);
  EXPECT_GT(lct.pitch, base.pitch + 1 * kDeg);
}
