#include "avfed/models/fixedwing/coefficients.hpp"

namespace avfed::models::fixedwing {

std::string_view VariableName(Variable v) {
  switch (v) {
    case Variable::kAlpha:
      return "alpha";
    case Variable::kBeta:
      return "beta";
    case Variable::kFlap:
      return "flap";
    case Variable::kElevator:
      return "elevator";
    case Variable::kRudder:
      return "rudder";
    case Variable::kAileronLeft:
      return "aileron_left";
    case Variable::kAileronRight:
      return "aileron_right";
    case Variable::kElevatorTab:
      return "elevator_tab";
    case Variable::kRudderTab:
      return "rudder_tab";
    case Variable::kAileronLeftTab:
      return "aileron_left_tab";
    case Variable::kAileronRightTab:
      return "aileron_right_tab";
    case Variable::kThrustCoefficient:
      return "thrust_coefficient";
    case Variable::kThrustCoefficientLeft:
      return "thrust_coefficient_left";
    case Variable::kThrustCoefficientRight:
      return "thrust_coefficient_right";
    case Variable::kThrustCoefficientDifference:
      return "thrust_coefficient_difference";
    case Variable::kMach:
      return "mach";
    case Variable::kHeightOverSpan:
      return "height_over_span";
    case Variable::kAdvanceRatio:
      return "advance_ratio";
    case Variable::kCount:
      break;
  }
  return "?";
}

bool VariableIsAngle(Variable v) {
  switch (v) {
    case Variable::kAlpha:
    case Variable::kBeta:
    case Variable::kFlap:
    case Variable::kElevator:
    case Variable::kRudder:
    case Variable::kAileronLeft:
    case Variable::kAileronRight:
    case Variable::kElevatorTab:
    case Variable::kRudderTab:
    case Variable::kAileronLeftTab:
    case Variable::kAileronRightTab:
      return true;
    default:
      return false;
  }
}

}  // namespace avfed::models::fixedwing
