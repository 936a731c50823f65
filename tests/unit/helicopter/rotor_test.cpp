// Blade-element rotor of the tandem model against textbook closed forms (uniform inflow, linear
// twist, small angles): hover thrust (Johnson, Helicopter Theory, sect. 2.4) and coning and
// first-harmonic flapping in forward flight (Bramwell / Johnson closed forms for e = 0).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>

#include "avfed/stabder/tandem.hpp"

namespace st = avfed::stabder;

namespace {
std::string SourceDir() {
  const char* s = std::getenv("AVFED_SOURCE_DIR");
  return s ? s : AVFED_TEST_SOURCE_DIR;
}
// A reference rotor: the CH-47B rotor with no cut-out, no tip loss, ~zero hinge offset, zero
// zero-lift angle and drag, no shaft tilt, no interference, kappa 1 and no fuselage.
st::TandemParameters Reference() {
  auto p =
      st::TandemParameters::FromFile(avfed::fedkit::LoadConfigFile(SourceDir() + "/models/helicopter/data/ch47b.toml"));
  p.root_cutout = 1e-3;
  p.hinge_offset = 1e-4;
  p.tip_loss = 1 - 1e-9;
  p.zero_lift_angle = 0;
  p.cd0 = p.cd2 = p.drag_rise_factor = 0;
  p.hover_mutual_factor = p.wake_full_factor = 0;
  p.induced_power_factor = 1;
  for (auto& r : p.rotors) r.shaft_tilt_forward_rad = 0;
  p.drag_area_x = p.drag_area_y = p.drag_area_z = 0;
  p.pitch_munk_volume = p.yaw_munk_volume = p.fin_area = 0;
  p.azimuth_stations = 36;
  return p;
}
}  // namespace

TEST(Rotor, HoverThrustMatchesBladeElementMomentumClosedForm) {
  const auto p = Reference();
  const st::TandemModel m(p);
  const double sigma = p.blades * p.chord / (M_PI * p.radius), OmR = p.omega * p.radius;
  for (double collective : {-0.03, 0.0, 0.03}) {
    st::RotorStates rs;
    const auto l = m.Evaluate(Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(), {0, collective, 0, 0}, rs);
    const double lam = l.rotor[0].induced_velocity_mps / OmR;
    const double th75 = p.collective_pitch_at_mid + p.collective_gearing * collective;
    // CT = sigma a / 2 (theta_75 / 3 - lambda / 2) for linear twist about 0.75 R.
    const double ct_closed = sigma * p.lift_slope / 2 * (th75 / 3 - lam / 2);
    const double ct = l.rotor[0].thrust_n / (p.air_density * M_PI * p.radius * p.radius * OmR * OmR);
    EXPECT_NEAR(ct, ct_closed, 0.02 * ct_closed) << "theta75 " << th75;
    // Momentum: lambda = sqrt(CT / 2) in hover.
    EXPECT_NEAR(lam, std::sqrt(ct / 2), 1e-6);
  }
}

TEST(Rotor, ConingAndFlappingMatchClosedFormsInForwardFlight) {
  const auto p = Reference();
  const st::TandemModel m(p);
  const double OmR = p.omega * p.radius;
  const double Ib = p.blade_mass / (p.radius * (1 - p.hinge_offset)) * std::pow(p.radius * (1 - p.hinge_offset), 3) / 3;
  const double gamma = p.air_density * p.lift_slope * p.chord * std::pow(p.radius, 4) / Ib;
  for (double mu : {0.1, 0.2}) {
    st::RotorStates rs;
    const auto l = m.Evaluate(Eigen::Vector3d(mu * OmR, 0, 0), Eigen::Vector3d::Zero(), {0, 0, 0, 0}, rs);
    const auto& r = l.rotor[0];  // forward rotor, counter-clockwise
    const double lam = r.induced_velocity_mps / OmR;
    const double th0 = p.collective_pitch_at_mid - 0.75 * p.twist;  // root pitch
    const double tw = p.twist;
    const double beta0 = gamma * (th0 / 8 * (1 + mu * mu) + tw / 10 * (1 + 5.0 / 6 * mu * mu) - lam / 6);
    const double a1 = 2 * mu * (4.0 / 3 * th0 + tw - lam) / (1 - mu * mu / 2);
    const double b1 = 4.0 / 3 * mu * beta0 / (1 + mu * mu / 2);
    // Our harmonics: beta = b0 + bc cos(psi) + bs sin(psi), psi from the tail: bc = -a1, bs = -b1.
    EXPECT_NEAR(r.coning, beta0, 0.05 * beta0) << "mu " << mu;
    EXPECT_NEAR(r.flap_cos, -a1, 0.08 * a1) << "mu " << mu;
    EXPECT_NEAR(r.flap_sin, -b1, 0.10 * b1) << "mu " << mu;
    // The clockwise aft rotor flaps the mirror way laterally.
    EXPECT_NEAR(l.rotor[1].flap_sin, r.flap_sin, 1e-9);
  }
}
