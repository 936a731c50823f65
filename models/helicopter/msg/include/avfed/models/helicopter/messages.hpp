// Mapping between the pure helicopter and winds models and their IDL messages (plain generated
// structs, no DDS): for the federate wrappers. The header stamp is left to the caller.
#pragma once
#include "avfed/helicopter.hpp"
#include "avfed/models/helicopter/helicopter.hpp"
#include "avfed/models/winds/winds.hpp"
#include "avfed/winds.hpp"

namespace avfed::models::helicopter {

void ToMessage(const HelicopterOutputs& o, avfed::msg::HelicopterOutput& m);
void ToMessage(const avfed::models::winds::WindSample& w, int wind_model, avfed::msg::WindOutput& m);
// Stick command -> the stick part of HelicopterInputs (wind and commands untouched).
void FromMessage(const avfed::msg::StickCommand& c, HelicopterInputs& in);

}  // namespace avfed::models::helicopter
