// Shared by the avionics wrappers: how a federate's scenario table reaches a model's own loader.
#pragma once
#include <initializer_list>
#include <string>

#include <toml++/toml.h>

#include "avfed/fedkit/core.hpp"

namespace avfed::avionics {

// The key path of a federate's config, for the models' error messages.
inline std::string PathOf(const fedkit::Context& ctx) { return "federates." + ctx.name() + ".config"; }

// Everything but the keys the wrapper itself reads goes to the model's loader, which rejects
// unknown keys naming them.
inline toml::table ModelTable(const fedkit::Context& ctx, std::initializer_list<const char*> wrapper_keys) {
  toml::table t = ctx.config().Raw();
  for (const char* k : wrapper_keys) t.erase(k);
  return t;
}

}  // namespace avfed::avionics
