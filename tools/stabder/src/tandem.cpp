#include "avfed/stabder/tandem.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "avfed/model_config/common.hpp"

namespace avfed::stabder {
namespace {

using Eigen::Matrix3d;
using Eigen::Vector3d;

// Gauss-Legendre nodes and weights on [-1, 1] (Newton on P_n; Abramowitz & Stegun 25.4.29).
template <std::size_t N>
void GaussLegendre(std::array<double, N>& x, std::array<double, N>& w) {
  const int n = static_cast<int>(N);
  for (int i = 0; i < n; ++i) {
    double z = std::cos(M_PI * (i + 0.75) / (n + 0.5));
    double dp = 1;
    for (int it = 0; it < 100; ++it) {
      double p0 = 1, p1 = z;
      for (int k = 2; k <= n; ++k) {
        const double p2 = ((2.0 * k - 1) * z * p1 - (k - 1.0) * p0) / k;
        p0 = p1;
        p1 = p2;
      }
      const double pn = n == 1 ? z : p1;
      const double pnm1 = n == 1 ? 1 : p0;
      dp = n * (z * pn - pnm1) / (z * z - 1);
      const double dz = pn / dp;
      z -= dz;
      if (std::abs(dz) < 1e-16) break;
    }
    x[i] = z;
    w[i] = 2 / ((1 - z * z) * dp * dp);
  }
}

// Leishman's empirical induced velocity in axial descent, v_i / v_h for -2 <= Vc / v_h <= 0
// (Principles of Helicopter Aerodynamics, 2nd ed., sect. 2.14.3), divided by its kappa 1.15.
double LeishmanDescentRatio(double eta) {
  const double k1 = -1.125, k2 = -1.372, k3 = -1.718, k4 = -0.655;
  return (1.15 + eta * (k1 + eta * (k2 + eta * (k3 + eta * k4)))) / 1.15;
}

}  // namespace

TandemParameters TandemParameters::FromFile(const avfed::fedkit::Config& f) {
  using avfed::model_config::ParameterNumber;
  using avfed::model_config::ParameterNumbers;
  TandemParameters p;
  p.mass_kg = ParameterNumber(f, "vehicle.gross_mass");
  p.ixx = ParameterNumber(f, "vehicle.ixx");
  p.iyy = ParameterNumber(f, "vehicle.iyy");
  p.izz = ParameterNumber(f, "vehicle.izz");
  p.ixz = ParameterNumber(f, "vehicle.ixz");
  p.gravity = ParameterNumber(f, "vehicle.gravity");
  p.air_density = ParameterNumber(f, "vehicle.air_density");
  p.speed_of_sound = ParameterNumber(f, "vehicle.speed_of_sound");
  p.radius = ParameterNumber(f, "rotor.radius");
  p.blades = ParameterNumber(f, "rotor.blades");
  p.chord = ParameterNumber(f, "rotor.chord");
  p.omega = ParameterNumber(f, "rotor.rotor_speed");
  p.lift_slope = ParameterNumber(f, "rotor.lift_curve_slope");
  p.zero_lift_angle = ParameterNumber(f, "rotor.zero_lift_angle");
  p.cd0 = ParameterNumber(f, "rotor.profile_drag_cd0");
  p.cd2 = ParameterNumber(f, "rotor.profile_drag_cd2");
  p.drag_divergence_mach = ParameterNumber(f, "rotor.drag_divergence_mach");
  p.drag_rise_factor = ParameterNumber(f, "rotor.drag_rise_factor");
  p.twist = ParameterNumber(f, "rotor.twist");
  p.root_cutout = ParameterNumber(f, "rotor.root_cutout");
  p.tip_loss = ParameterNumber(f, "rotor.tip_loss");
  p.hinge_offset = ParameterNumber(f, "rotor.hinge_offset");
  p.blade_mass = ParameterNumber(f, "rotor.blade_mass");
  p.induced_power_factor = ParameterNumber(f, "rotor.induced_power_factor");
  p.azimuth_stations = static_cast<int>(ParameterNumber(f, "rotor.azimuth_stations"));
  const char* names[2] = {"forward_rotor", "aft_rotor"};
  for (int j = 0; j < 2; ++j) {
    const std::string s = names[j];
    p.rotors[j].hub_body_m = {ParameterNumber(f, s + ".hub_x"), ParameterNumber(f, s + ".hub_y"),
                              ParameterNumber(f, s + ".hub_z")};
    p.rotors[j].shaft_tilt_forward_rad = ParameterNumber(f, s + ".shaft_tilt_forward");
    p.rotors[j].rotation_sense = ParameterNumber(f, s + ".rotation_sense");
    if (std::abs(std::abs(p.rotors[j].rotation_sense) - 1) > 0) f.Table(s).Fail("rotation_sense", "must be +1 or -1");
  }
  p.hover_mutual_factor = ParameterNumber(f, "interference.hover_mutual_factor");
  p.wake_full_factor = ParameterNumber(f, "interference.wake_full_factor");
  p.wake_width = ParameterNumber(f, "interference.wake_width");
  p.drag_area_x = ParameterNumber(f, "fuselage.drag_area_x");
  p.drag_area_y = ParameterNumber(f, "fuselage.drag_area_y");
  p.drag_area_z = ParameterNumber(f, "fuselage.drag_area_z");
  p.pitch_munk_volume = ParameterNumber(f, "fuselage.pitch_munk_volume");
  p.pitch_moment_volume = ParameterNumber(f, "fuselage.pitch_moment_volume");
  p.yaw_munk_volume = ParameterNumber(f, "fuselage.yaw_munk_volume");
  p.fin_area = ParameterNumber(f, "fuselage.fin_area");
  p.fin_lift_slope = ParameterNumber(f, "fuselage.fin_lift_slope");
  p.fin_x = ParameterNumber(f, "fuselage.fin_x");
  p.fin_z = ParameterNumber(f, "fuselage.fin_z");
  p.collective_pitch_at_mid = ParameterNumber(f, "controls.collective_pitch_at_mid");
  p.collective_gearing = ParameterNumber(f, "controls.collective_gearing");
  p.dcp_gearing = ParameterNumber(f, "controls.dcp_gearing");
  p.lateral_gearing = ParameterNumber(f, "controls.lateral_gearing");
  p.directional_gearing = ParameterNumber(f, "controls.directional_gearing");
  for (double kt : ParameterNumbers(f, "controls.lct_schedule_airspeeds"))
    p.lct_airspeeds_mps.push_back(kt * 1852.0 / 3600.0);
  p.lct_tilt[0] = ParameterNumbers(f, "controls.lct_forward_rotor");
  p.lct_tilt[1] = ParameterNumbers(f, "controls.lct_aft_rotor");
  for (const auto& t : p.lct_tilt)
    if (t.size() != p.lct_airspeeds_mps.size() || t.empty())
      f.Table("controls").Fail("lct_schedule_airspeeds", "the lct_* arrays must be non-empty and of equal length");
  for (std::size_t i = 1; i < p.lct_airspeeds_mps.size(); ++i)
    if (!(p.lct_airspeeds_mps[i] > p.lct_airspeeds_mps[i - 1]))
      f.Table("controls").Fail("lct_schedule_airspeeds", "must increase");
  return p;
}

double TandemParameters::LongitudinalCyclicTrim(int rotor, double v) const {
  const auto& x = lct_airspeeds_mps;
  const auto& y = lct_tilt[rotor];
  if (x.empty()) return 0;
  if (v <= x.front()) return y.front();
  if (v >= x.back()) return y.back();
  std::size_t i = 0;
  while (v > x[i + 1]) ++i;
  return y[i] + (v - x[i]) / (x[i + 1] - x[i]) * (y[i + 1] - y[i]);
}

struct TandemModel::RotorInput {
  Vector3d hub_velocity;  // hub relative to the air, own CCW shaft frame
  Vector3d rates;         // shaft angular velocity, own CCW shaft frame
  double theta0 = 0, theta_cos = 0, theta_sin = 0;
};

TandemModel::TandemModel(TandemParameters p) : p_(std::move(p)) {
  if (p_.azimuth_stations < 8) throw std::invalid_argument("rotor.azimuth_stations must be >= 8");
  // Radial nodes: 8 Gauss points root..tip-loss radius (lift and drag), 2 beyond (drag only).
  std::array<double, 8> x8, w8;
  std::array<double, 2> x2, w2;
  GaussLegendre(x8, w8);
  GaussLegendre(x2, w2);
  const double R = p_.radius, r0 = p_.root_cutout * R, rb = p_.tip_loss * R;
  for (int i = 0; i < 8; ++i) {
    radial_nodes_[i] = 0.5 * (r0 + rb) + 0.5 * (rb - r0) * x8[i];
    radial_weights_[i] = 0.5 * (rb - r0) * w8[i];
    radial_lift_[i] = 1;
  }
  for (int i = 0; i < 2; ++i) {
    radial_nodes_[8 + i] = 0.5 * (rb + R) + 0.5 * (R - rb) * x2[i];
    radial_weights_[8 + i] = 0.5 * (R - rb) * w2[i];
    radial_lift_[8 + i] = 0;
  }
  std::array<double, 3> x3, w3;
  GaussLegendre(x3, w3);
  const double e = p_.hinge_offset * R;
  for (int i = 0; i < 3; ++i) {
    mass_nodes_[i] = 0.5 * (e + R) + 0.5 * (R - e) * x3[i];
    mass_weights_[i] = 0.5 * (R - e) * w3[i];
  }
  mass_per_length_ = p_.blade_mass / (R - e);
  flap_inertia_ = mass_per_length_ * std::pow(R - e, 3) / 3;
  disc_area_ = M_PI * R * R;
  for (int j = 0; j < 2; ++j) {
    const double i = p_.rotors[j].shaft_tilt_forward_rad;
    // Rows: shaft x (forward, in the disc), y (right), z (down the shaft; thrust along -z).
    body_to_shaft_[j] << std::cos(i), 0, std::sin(i), 0, 1, 0, -std::sin(i), 0, std::cos(i);
  }
}

void TandemModel::RotorPass(const RotorInput& in, const std::array<double, 4>& x, Vector3d& force, Vector3d& moment,
                            std::array<double, 3>& flap) const {
  const double rho = p_.air_density, c = p_.chord, Om = p_.omega, R = p_.radius;
  const double e = p_.hinge_offset * R;
  const Vector3d& w = in.rates;
  const Vector3d air_at_hub(-in.hub_velocity.x(), -in.hub_velocity.y(), -in.hub_velocity.z() + x[3] * Om * R);
  const int N = p_.azimuth_stations;
  force.setZero();
  moment.setZero();
  double m0 = 0, mc = 0, ms = 0;
  for (int k = 0; k < N; ++k) {
    const double psi = 2 * M_PI * k / N;
    const double cp = std::cos(psi), sp = std::sin(psi);
    const double beta = x[0] + x[1] * cp + x[2] * sp;
    const double db = -x[1] * sp + x[2] * cp;  // d beta / d psi
    const double ddb = -(x[1] * cp + x[2] * sp);
    const double cb = std::cos(beta), sb = std::sin(beta);
    const Vector3d er(-cp * cb, sp * cb, -sb), et(sp, cp, 0), en(sb * cp, -sb * sp, -cb);
    const Vector3d hinge(-e * cp, e * sp, 0);
    const double pitch_cyc = in.theta0 + in.theta_cos * cp + in.theta_sin * sp;
    Vector3d blade_force = Vector3d::Zero(), blade_moment = Vector3d::Zero();
    double flap_moment = 0;
    // Aerodynamic loads (blade element, quasi-steady, uniform inflow).
    for (std::size_t i = 0; i < radial_nodes_.size(); ++i) {
      const double r = radial_nodes_[i], sh = r - e;
      const Vector3d P = hinge + sh * er;
      const Vector3d v_rel = Om * ((e + sh * cb) * et + db * sh * en);
      const Vector3d W = air_at_hub - (v_rel + w.cross(P));
      const double ut = -W.dot(et), up = -W.dot(en);
      const double u2 = ut * ut + up * up, U = std::sqrt(u2);
      const double alpha = pitch_cyc + p_.twist * (r / R - 0.75) - std::atan2(up, ut) - p_.zero_lift_angle;
      const double cl = radial_lift_[i] * 0.5 * p_.lift_slope * std::sin(2 * alpha);
      const double sa = std::sin(alpha), mach = U / p_.speed_of_sound;
      const double over = std::max(0.0, mach - p_.drag_divergence_mach);
      const double cd = p_.cd0 + p_.cd2 * sa * sa + p_.drag_rise_factor * over * over;
      const Vector3d dF =
          (0.5 * rho * c * U * radial_weights_[i]) * (cl * (ut * en - up * et) - cd * (ut * et + up * en));
      blade_force += dF;
      blade_moment += P.cross(dF);
      flap_moment += sh * dF.dot(en);
    }
    // Blade inertia (d'Alembert), uniform blade from the hinge to the tip, steady shaft rates.
    for (std::size_t i = 0; i < mass_nodes_.size(); ++i) {
      const double sh = mass_nodes_[i] - e;
      const Vector3d P = hinge + sh * er;
      const Vector3d v_rel = Om * ((e + sh * cb) * et + db * sh * en);
      const Vector3d d2psi((e + sh * cb) * cp, -(e + sh * cb) * sp, 0);
      const Vector3d a_rel = Om * Om * (d2psi - 2 * db * sh * sb * et - db * db * sh * er + ddb * sh * en);
      const Vector3d a = a_rel + 2 * w.cross(v_rel) + w.cross(w.cross(P));
      const Vector3d dF = (-mass_per_length_ * mass_weights_[i]) * a;
      blade_force += dF;
      blade_moment += P.cross(dF);
      flap_moment += sh * dF.dot(en);
    }
    force += blade_force;
    moment += blade_moment;
    m0 += flap_moment;
    mc += flap_moment * cp;
    ms += flap_moment * sp;
  }
  force *= p_.blades / N;
  moment *= p_.blades / N;
  const double scale = 1 / (flap_inertia_ * Om * Om * N);
  flap = {m0 * scale, 2 * mc * scale, 2 * ms * scale};
}

void TandemModel::Residual(const std::array<RotorInput, 2>& in, const RotorStates& s, std::array<double, 8>& res,
                           Loads* loads) const {
  const double OmR = p_.omega * p_.radius, rho = p_.air_density;
  const double kappa = p_.induced_power_factor;
  for (int j = 0; j < 2; ++j) {
    const int o = 1 - j;
    const auto& xj = s.x[j];
    // Forward-to-aft (and, in rearward flight, aft-to-forward) interference: the downstream rotor
    // sees k * v_i of the upstream one; k blends a hover mutual-overlap factor into a wake-immersion
    // factor as the wake skews, and falls off as the wake passes below the higher downstream hub.
    const Vector3d& vo = in[o].hub_velocity;  // upstream rotor's hub velocity, own shaft frame
    const double vi_o = s.x[o][3] * OmR;
    const double horiz2 = vo.x() * vo.x() + vo.y() * vo.y();
    const double vert = vi_o - vo.z();
    const double skew = horiz2 / (horiz2 + vert * vert + 1e-9);
    const Vector3d sep = p_.rotors[j].hub_body_m - p_.rotors[o].hub_body_m;
    const double dist = std::hypot(sep.x(), sep.y());
    // Air flows backwards over the vehicle in forward flight: downstream direction = -hub velocity.
    // Smooth in the hub velocity everywhere (also through hover), so central differences are clean.
    const double horiz = std::sqrt(horiz2 + 9.0);  // 3 m/s blend: wider than the FD steps
    const double cosd = (-vo.x() * sep.x() / dist) / horiz;
    const double downstream = 0.25 * (1 + cosd) * (1 + cosd);
    const double drop = dist * vert * horiz / (horiz2 + vert * vert + 1e-9);
    const double gap = drop + (p_.rotors[o].hub_body_m.z() - p_.rotors[j].hub_body_m.z());
    const double width = p_.wake_width * p_.radius;
    const double k = (1 - skew) * p_.hover_mutual_factor +
                     skew * downstream * p_.wake_full_factor * std::exp(-(gap / width) * (gap / width));
    const double lam_int = k * s.x[o][3];

    RotorInput rin = in[j];
    std::array<double, 4> xe = xj;
    xe[3] = xj[3] + lam_int;
    Vector3d F, M;
    std::array<double, 3> flap;
    RotorPass(rin, xe, F, M, flap);
    const double T = -F.z();
    const double power = M.z() * p_.omega;  // drag torque (CCW frame: along +z) x rotor speed
    const double ct = T / (rho * disc_area_ * OmR * OmR);
    const double mu2 =
        (rin.hub_velocity.x() * rin.hub_velocity.x() + rin.hub_velocity.y() * rin.hub_velocity.y()) / (OmR * OmR);
    const double muz = rin.hub_velocity.z() / OmR;
    // Empirical vortex-ring correction: scale Glauert's induced velocity towards Leishman's
    // axial-descent curve, smoothly zero at hover and faded out with in-plane speed.
    const double vh = std::sqrt(std::abs(T) / (2 * rho * disc_area_));
    const double eta = -rin.hub_velocity.z() / std::max(vh, 1e-3);
    const double mubar = std::sqrt(mu2) * OmR / std::max(vh, 1e-3);
    double vrs = 1;
    bool in_vrs = false;
    if (eta < 0 && eta > -2) {
      const double glauert = 0.5 * (-eta + std::sqrt(eta * eta + 4));
      const double g = std::max(0.0, LeishmanDescentRatio(eta) / glauert - 1);
      vrs = 1 + g * (1 - std::exp(-(eta / 0.25) * (eta / 0.25))) * std::exp(-(mubar / 0.5) * (mubar / 0.5));
      in_vrs = eta < -0.25 && mubar < 1.0;
    }
    const double lam_total = xj[3] + lam_int - muz;
    const double mom = kappa * vrs * ct / (2 * std::sqrt(mu2 + lam_total * lam_total));
    res[4 * j + 0] = flap[0];
    res[4 * j + 1] = flap[1];
    res[4 * j + 2] = flap[2];
    res[4 * j + 3] = (xj[3] - mom) * 10;
    if (loads) {
      // Back to body axes (undo the clockwise rotor's mirror), moments about the CG.
      const double sgn = p_.rotors[j].rotation_sense;
      if (sgn < 0) {
        F.y() = -F.y();
        M.x() = -M.x();
        M.z() = -M.z();
      }
      const Vector3d Fb = body_to_shaft_[j].transpose() * F;
      const Vector3d Mb = body_to_shaft_[j].transpose() * M + p_.rotors[j].hub_body_m.cross(Fb);
      loads->force_body_n += Fb;
      loads->moment_body_nm += Mb;
      auto& rep = loads->rotor[j];
      rep.thrust_n = T;
      rep.power_w = power;
      rep.induced_velocity_mps = (xj[3] + lam_int) * OmR;
      rep.interference_ratio = k;
      rep.coning = xj[0];
      rep.flap_cos = xj[1];
      rep.flap_sin = xj[2];
      rep.advance_ratio = std::sqrt(mu2);
      rep.vrs_factor = vrs;
      rep.in_vortex_ring = in_vrs;
    }
  }
}

Loads TandemModel::Evaluate(const Vector3d& air_velocity_body, const Vector3d& rates_body, const Sticks& st,
                            RotorStates& guess) const {
  std::array<RotorInput, 2> in;
  for (int j = 0; j < 2; ++j) {
    const auto& g = p_.rotors[j];
    const double sgn = g.rotation_sense;
    Vector3d v = body_to_shaft_[j] * (air_velocity_body + rates_body.cross(g.hub_body_m));
    Vector3d w = body_to_shaft_[j] * rates_body;
    if (sgn < 0) {  // a clockwise rotor is a counter-clockwise one in the y-mirrored frame
      v.y() = -v.y();
      w.x() = -w.x();
      w.z() = -w.z();
    }
    in[j].hub_velocity = v;
    in[j].rates = w;
    // Tandem mixing (TM 1-1520-240-10 2-5-1): collective on both; forward stick lowers the forward
    // and raises the aft collective (DCP); lateral stick tilts both discs the same way; right pedal
    // tilts the forward disc right and the aft disc left.
    const double dcp = (j == 0 ? -1.0 : 1.0) * p_.dcp_gearing * st.longitudinal;
    in[j].theta0 = p_.collective_pitch_at_mid + p_.collective_gearing * st.collective + dcp;
    const double tilt_right =
        p_.lateral_gearing * st.lateral + (j == 0 ? 1.0 : -1.0) * p_.directional_gearing * st.directional;
    // CCW frame: cosine pitch (max over the tail) flaps the disc left 90 deg later; sine pitch flaps it back.
    in[j].theta_cos = -sgn * tilt_right;
    in[j].theta_sin = -p_.LongitudinalCyclicTrim(j, air_velocity_body.x());
  }
  // Inner equilibrium: chord-Newton on the 8 flap/inflow residuals, FD Jacobian refreshed when slow.
  std::array<double, 8> r{}, r2{};
  Residual(in, guess, r, nullptr);
  auto norm = [](const std::array<double, 8>& a) {
    double m = 0;
    for (double v : a) m = std::max(m, std::abs(v));
    return m;
  };
  Eigen::Matrix<double, 8, 8> J;
  Eigen::PartialPivLU<Eigen::Matrix<double, 8, 8>> lu;
  bool have_jacobian = false;
  double rn = norm(r);
  int it = 0;
  for (; it < 60 && rn > 1e-13; ++it) {
    if (!have_jacobian) {
      for (int c = 0; c < 8; ++c) {
        RotorStates s2 = guess;
        const double h = 1e-6;
        s2.x[c / 4][c % 4] += h;
        Residual(in, s2, r2, nullptr);
        for (int k = 0; k < 8; ++k) J(k, c) = (r2[k] - r[k]) / h;
      }
      lu.compute(J);
      have_jacobian = true;
    }
    Eigen::Matrix<double, 8, 1> rv;
    for (int k = 0; k < 8; ++k) rv(k) = r[k];
    const Eigen::Matrix<double, 8, 1> dx = lu.solve(rv);
    RotorStates next = guess;
    for (int c = 0; c < 8; ++c) next.x[c / 4][c % 4] -= dx(c);
    Residual(in, next, r2, nullptr);
    const double n2 = norm(r2);
    if (n2 > 0.5 * rn) have_jacobian = false;  // slow or diverging: refresh the Jacobian
    if (n2 < rn || !have_jacobian) {
      guess = next;
      r = r2;
      rn = n2;
    }
  }
  Loads loads;
  Residual(in, guess, r, &loads);
  loads.flap_inflow_residual = norm(r);
  loads.inner_iterations = it;
  // Fuselage: flat-plate drag per axis, Munk moments (unstable in pitch and yaw), aft pylon fin.
  const double rho = p_.air_density;
  const Vector3d& V = air_velocity_body;
  const double speed = V.norm();
  const Vector3d drag(-0.5 * rho * p_.drag_area_x * speed * V.x(), -0.5 * rho * p_.drag_area_y * speed * V.y(),
                      -0.5 * rho * p_.drag_area_z * speed * V.z());
  const double u_mag = std::sqrt(V.x() * V.x() + 0.25);  // smooth |u|
  const double fin_side = -0.5 * rho * p_.fin_lift_slope * p_.fin_area * u_mag * V.y();
  loads.force_body_n += drag + Vector3d(0, fin_side, 0);
  loads.moment_body_nm +=
      Vector3d(-p_.fin_z * fin_side,
               rho * p_.pitch_munk_volume * V.x() * V.z() + 0.5 * rho * speed * speed * p_.pitch_moment_volume,
               -rho * p_.yaw_munk_volume * V.x() * V.y() + p_.fin_x * fin_side);
  return loads;
}

}  // namespace avfed::stabder
