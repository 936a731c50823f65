// The aerodynamic coefficient functions of Whirlwind Report R-64 (Revision 1, April 1946),
// eqs. 26-48, as tables of one to five variables, and the report's constants K_n and manual
// settings M_n. The list below is the only description of the tables: the model evaluates them
// and the data reader fills them from it.
#pragma once
#include <array>
#include <cstdint>
#include <string_view>

#include "avfed/models/fixedwing/table.hpp"

namespace avfed::models::fixedwing {

// Variables a coefficient table can depend on. Angles are radians in the model (degrees in the
// data files). Sideslip is the usual beta = asin(v / V); the report's delta is -beta.
enum class Variable : std::uint8_t {
  kAlpha,
  kBeta,
  kFlap,
  kElevator,
  kRudder,
  kAileronLeft,
  kAileronRight,
  kElevatorTab,
  kRudderTab,
  kAileronLeftTab,
  kAileronRightTab,
  kThrustCoefficient,            // T'_c, sum over the engines (eq. 88; the report's T'_c2+3 for a twin)
  kThrustCoefficientLeft,        // engines left of the plane of symmetry (T'_c2); a centre engine counts half
  kThrustCoefficientRight,       // engines right of it (T'_c3)
  kThrustCoefficientDifference,  // left - right (T'_c2 - T'_c3)
  kMach,                         // eq. 80
  kHeightOverSpan,               // wheel height / span (eq. 29 ground effect, zero at h = b)
  kAdvanceRatio,                 // J = V / (n D), eq. 76
  kCount
};
inline constexpr int kVariableCount = static_cast<int>(Variable::kCount);
std::string_view VariableName(Variable v);
bool VariableIsAngle(Variable v);
// Tables whose values are angles (degrees in the data files): the stall angle.
inline bool TableValueIsAngle(std::string_view table) { return table == "stall_angle"; }

#define AVFED_FW_V(name) ::avfed::models::fixedwing::Variable::k##name
// X(member, dimensions, report function, equation, axes...). Absent tables contribute nothing,
// except the factor tables f2 and f44, which default to 1.
#define AVFED_FIXEDWING_TABLES(X)                                                                                     \
  X(lift_basic, 3, "f1", "26", AVFED_FW_V(Alpha), AVFED_FW_V(Flap), AVFED_FW_V(ThrustCoefficient))                    \
  X(lift_sideslip_factor, 1, "f2", "26", AVFED_FW_V(Beta))                                                            \
  X(lift_elevator, 1, "f3", "26", AVFED_FW_V(Elevator))                                                               \
  X(lift_mach, 2, "f4", "26", AVFED_FW_V(Alpha), AVFED_FW_V(Mach))                                                    \
  X(drag_basic, 2, "f5", "27", AVFED_FW_V(Alpha), AVFED_FW_V(Flap))                                                   \
  X(drag_sideslip, 1, "f6", "27", AVFED_FW_V(Beta))                                                                   \
  X(drag_rudder, 2, "f7", "27", AVFED_FW_V(Rudder), AVFED_FW_V(Beta))                                                 \
  X(drag_elevator, 2, "f8", "27", AVFED_FW_V(Elevator), AVFED_FW_V(Alpha))                                            \
  X(drag_mach, 2, "Mach", "27", AVFED_FW_V(Alpha), AVFED_FW_V(Mach))                                                  \
  X(side_sideslip, 2, "f10", "28", AVFED_FW_V(Beta), AVFED_FW_V(ThrustCoefficient))                                   \
  X(side_rudder, 1, "f11", "28", AVFED_FW_V(Rudder))                                                                  \
  X(pitch_basic, 4, "f12", "29", AVFED_FW_V(Alpha), AVFED_FW_V(Elevator), AVFED_FW_V(Flap),                           \
    AVFED_FW_V(ThrustCoefficient))                                                                                    \
  X(pitch_thrust_asymmetry, 2, "f13", "29", AVFED_FW_V(Alpha), AVFED_FW_V(ThrustCoefficientDifference))               \
  X(pitch_sideslip, 2, "f14", "29", AVFED_FW_V(Beta), AVFED_FW_V(Alpha))                                              \
  X(pitch_rudder, 2, "f15", "29", AVFED_FW_V(Rudder), AVFED_FW_V(Beta))                                               \
  X(pitch_mach, 2, "f16", "29", AVFED_FW_V(Alpha), AVFED_FW_V(Mach))                                                  \
  X(pitch_ground_effect, 1, "f17", "29", AVFED_FW_V(HeightOverSpan))                                                  \
  X(yaw_sideslip, 3, "f18", "30", AVFED_FW_V(Beta), AVFED_FW_V(Flap), AVFED_FW_V(Alpha))                              \
  X(yaw_rudder, 3, "f19", "30", AVFED_FW_V(Beta), AVFED_FW_V(Rudder), AVFED_FW_V(ThrustCoefficient))                  \
  X(yaw_thrust_asymmetry, 1, "f19.1", "30", AVFED_FW_V(ThrustCoefficientDifference))                                  \
  X(yaw_aileron_left, 2, "f20", "30", AVFED_FW_V(AileronLeft), AVFED_FW_V(Alpha))                                     \
  X(yaw_aileron_right, 2, "f21", "30", AVFED_FW_V(AileronRight), AVFED_FW_V(Alpha))                                   \
  X(roll_sideslip, 3, "f23", "31", AVFED_FW_V(Beta), AVFED_FW_V(Alpha), AVFED_FW_V(Flap))                             \
  X(roll_aileron_left, 2, "f24", "31", AVFED_FW_V(Alpha), AVFED_FW_V(AileronLeft))                                    \
  X(roll_aileron_right, 2, "f25", "31", AVFED_FW_V(Alpha), AVFED_FW_V(AileronRight))                                  \
  X(roll_rudder, 1, "f26", "31", AVFED_FW_V(Rudder))                                                                  \
  X(pitch_damping, 1, "f27", "32", AVFED_FW_V(ThrustCoefficient))                                                     \
  X(pitch_alpha_rate, 1, "f28", "33", AVFED_FW_V(ThrustCoefficient))                                                  \
  X(yaw_damping, 2, "f29", "34", AVFED_FW_V(Alpha), AVFED_FW_V(Flap))                                                 \
  X(yaw_roll_rate, 2, "f30", "35", AVFED_FW_V(Alpha), AVFED_FW_V(Flap))                                               \
  X(roll_damping, 2, "f32", "36", AVFED_FW_V(Alpha), AVFED_FW_V(Flap))                                                \
  X(roll_yaw_rate, 2, "f34", "37", AVFED_FW_V(Alpha), AVFED_FW_V(Flap))                                               \
  X(stall_angle, 2, "stall", "4.4", AVFED_FW_V(Flap), AVFED_FW_V(ThrustCoefficient))                                  \
  X(elevator_hinge, 5, "f38", "40", AVFED_FW_V(Alpha), AVFED_FW_V(Flap), AVFED_FW_V(Elevator),                        \
    AVFED_FW_V(ThrustCoefficientLeft), AVFED_FW_V(ThrustCoefficientRight))                                            \
  X(elevator_tab_hinge, 3, "f39", "40", AVFED_FW_V(ElevatorTab), AVFED_FW_V(Elevator), AVFED_FW_V(ThrustCoefficient)) \
  X(elevator_hinge_pitch_rate, 2, "f40", "41", AVFED_FW_V(ThrustCoefficientLeft), AVFED_FW_V(ThrustCoefficientRight)) \
  X(elevator_hinge_alpha_rate, 2, "f41", "42", AVFED_FW_V(ThrustCoefficientLeft), AVFED_FW_V(ThrustCoefficientRight)) \
  X(rudder_hinge, 4, "f42", "43", AVFED_FW_V(Beta), AVFED_FW_V(Rudder), AVFED_FW_V(ThrustCoefficientLeft),            \
    AVFED_FW_V(ThrustCoefficientRight))                                                                               \
  X(rudder_tab_hinge, 3, "f43", "43", AVFED_FW_V(RudderTab), AVFED_FW_V(Rudder), AVFED_FW_V(ThrustCoefficient))       \
  X(rudder_tab_sideslip_factor, 1, "f44", "43", AVFED_FW_V(Beta))                                                     \
  X(rudder_hinge_sideslip, 3, "f45", "43", AVFED_FW_V(Beta), AVFED_FW_V(Alpha), AVFED_FW_V(Flap))                     \
  X(rudder_hinge_yaw_rate, 1, "f46", "44", AVFED_FW_V(ThrustCoefficient))                                             \
  X(aileron_left_hinge, 3, "f47", "45", AVFED_FW_V(AileronLeft), AVFED_FW_V(Alpha), AVFED_FW_V(Flap))                 \
  X(aileron_left_hinge_sideslip, 2, "f48", "45", AVFED_FW_V(AileronLeft), AVFED_FW_V(Beta))                           \
  X(aileron_left_hinge_alpha, 2, "f49", "45", AVFED_FW_V(Alpha), AVFED_FW_V(Beta))                                    \
  X(aileron_left_tab_hinge, 1, "f50", "45", AVFED_FW_V(AileronLeftTab))                                               \
  X(aileron_right_hinge, 3, "f51", "46", AVFED_FW_V(AileronRight), AVFED_FW_V(Alpha), AVFED_FW_V(Flap))               \
  X(aileron_right_hinge_sideslip, 2, "f52", "46", AVFED_FW_V(AileronRight), AVFED_FW_V(Beta))                         \
  X(aileron_right_hinge_alpha, 2, "f53", "46", AVFED_FW_V(Alpha), AVFED_FW_V(Beta))                                   \
  X(aileron_right_tab_hinge, 1, "f54", "46", AVFED_FW_V(AileronRightTab))

struct TableInfo {
  std::string_view name;      // key in the data file: [tables.<name>]
  std::string_view function;  // the report's function number (f1 ... f54)
  std::string_view equation;  // the report's equation number
  int dimensions;
  std::array<Variable, 5> axes;
};

// Scalar constants of eqs. 26-48 (the report's K_n), named for what they multiply.
struct Constants {
  double lift_elevator_thrust = 0;       // K1: f3(dE) (1 + K1 T'c)
  double side_sideslip_alpha = 0;        // K10: beta alpha
  double side_sideslip_flap = 0;         // K11: beta dF
  double pitch_elevator_tab = 0;         // K17 (per rad)
  double pitch_gear = 0;                 // K24: landing gear (fraction down)
  double yaw_rudder_tab = 0;             // K26.9 (per rad)
  double aileron_divergence_speed = 0;   // V_d, m/s; 0 = rigid wing (no reduction)
  double aileron_reversal_exponent = 1;  // K27.1: (1 - V / V_d)^K27.1
  double roll_aileron_left_tab = 0;      // K36 (per rad)
  double roll_aileron_right_tab = 0;     // K37 (per rad)
  double yaw_damping_thrust = 0;         // K38.1: + K38.1 T'c in C_nr (eq. 34)
  // Eq. 38: tail pitching moment C_mt = K39.1 + K39.2 dF + K39.3 dE + (K39.4 + K39.5 T'c) alpha.
  std::array<double, 5> tail_pitch{};
  // Eq. 39: tail yawing moment C_nt = (K39.6 + K39.7 T'c) beta + (K39.8 + K39.9 T'c) dR.
  std::array<double, 4> tail_yaw{};
  double structural_pitch_reduction = 0;     // R_M (eq. 19): minus R_M C_mt
  double structural_yaw_reduction = 0;       // R_N (eq. 20): minus R_N C_nt
  double aileron_left_hinge_roll_rate = 0;   // K43 (eq. 47)
  double aileron_right_hinge_roll_rate = 0;  // K44 (eq. 48)
  double drag_gear = 0;                      // landing-gear drag increment at gear down (not in eq. 27 as printed)
  double thrust_coefficient_max = 10;        // 4.311: T'c grows without bound at zero speed; the data stop here
};

// The control engineer's dials: manual settings M_1 ... M_22 (all zero for the initial tests).
// Index n holds M_n (index 0 and 2 unused: M_2 is not in our copy of the report).
using ManualSettings = std::array<double, 23>;

struct AeroData {
#define AVFED_FW_MEMBER(member, n, f, eq, ...) Table<n> member;
  AVFED_FIXEDWING_TABLES(AVFED_FW_MEMBER)
#undef AVFED_FW_MEMBER
  Constants k;
};

// Calls f(const TableInfo&, Table<N>&) for every table, in the order above.
template <class A, class F>
void ForEachTable(A& data, F&& f) {
#define AVFED_FW_VISIT(member, n, fn, eq, ...) f(TableInfo{#member, fn, eq, n, {__VA_ARGS__}}, data.member);
  AVFED_FIXEDWING_TABLES(AVFED_FW_VISIT)
#undef AVFED_FW_VISIT
}

inline constexpr int kTableCount = [] {
  int n = 0;
#define AVFED_FW_COUNT(...) ++n;
  AVFED_FIXEDWING_TABLES(AVFED_FW_COUNT)
#undef AVFED_FW_COUNT
  return n;
}();

// Index of each table in ForEachTable order (for the clamped-lookup counters).
enum class TableIndex : int {
#define AVFED_FW_INDEX(member, ...) member,
  AVFED_FIXEDWING_TABLES(AVFED_FW_INDEX)
#undef AVFED_FW_INDEX
};

}  // namespace avfed::models::fixedwing
