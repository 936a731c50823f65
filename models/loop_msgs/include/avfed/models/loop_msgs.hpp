// Model <-> IDL sample mapping for the loop federates (plain generated structs, no DDS):
// estimator, guidance, control computer (avfed::msg::StickCommand of avfed/helicopter.idl),
// pilot and cockpit instruments. The caller fills the Stamp.
#pragma once
#include "avfed/helicopter.hpp"
#include "avfed/loop.hpp"
#include "avfed/models/cockpit.hpp"
#include "avfed/models/control.hpp"
#include "avfed/models/estimator.hpp"
#include "avfed/models/guidance.hpp"
#include "avfed/models/pilot.hpp"

namespace avfed::models::msgs {

avfed::msg::EstimatorOutput ToMsg(const estimator::EstimatorOutput& o, const avfed::msg::Stamp& st);
avfed::msg::GuidanceCommand ToMsg(const guidance::GuidanceOutput& o, const avfed::msg::Stamp& st);
avfed::msg::StickCommand ToMsg(const control::ControlOutput& o, const avfed::msg::Stamp& st);
avfed::msg::PilotStick ToMsg(const pilot::PilotOutput& o, const avfed::msg::Stamp& st);
avfed::msg::CockpitInstruments ToMsg(const cockpit::CockpitOutput& o, const avfed::msg::Stamp& st);

// Consumers' side: the control computer's inputs from the guidance command (velocity error, bank,
// heading, turn rate, gain schedule = commanded airspeed and descent rate) and the pilot stick;
// the attitude and rates are filled by the wrapper from the IMU samples.
void FromMsg(const avfed::msg::GuidanceCommand& g, control::ControlInputs& in);
void FromMsg(const avfed::msg::PilotStick& p, control::PilotInput& in);
// Override commands (ATC: source 1, pilot: source 2) <-> GuidanceOverride samples.
avfed::msg::GuidanceOverride ToMsg(const guidance::Override& o, int source, const avfed::msg::Stamp& st);
void FromMsg(const avfed::msg::GuidanceOverride& m, guidance::Override& o);
// Guidance inputs from the estimator sample (position, velocity, wind).
void FromMsg(const avfed::msg::EstimatorOutput& e, guidance::GuidanceInputs& in);

}  // namespace avfed::models::msgs
