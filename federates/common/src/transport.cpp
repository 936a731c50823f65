#include "avfed/fedkit/transport.hpp"

namespace avfed::fedkit {

std::unique_ptr<Transport> MakeTransport(const ParticipantConfig& config) {
  if (config.vendor == "cyclone") return MakeCycloneTransport(config);
  if (config.vendor == "fastdds") return MakeFastddsTransport(config);
  throw TransportError("unknown DDS vendor '" + config.vendor + "' (use cyclone or fastdds)");
}

}  // namespace avfed::fedkit
