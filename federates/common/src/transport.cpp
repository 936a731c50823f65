#include "avfed/fedkit/transport.hpp"

namespace avfed::fedkit {

std::unique_ptr<Transport> MakeTransport(const ParticipantConfig& config) {
  if (config.vendor == "cyclone") return MakeCycloneTransport(config);
  if (config.vendor == "fastdds") return MakeFastddsTransport(config);
  throw TransportError("unknown DDS vendor '" + config.vendor + "' (use cyclone or fastdds)");
}

std::unique_ptr<Writer> Transport::CreateWriterInPartition(const std::string& partition, const std::string& topic,
                                                           const TypeOps&, const EndpointQos&) {
  throw TransportError(vendor() + ": no writer for '" + topic + "' in partition '" + partition +
                       "' of the same participant");
}

}  // namespace avfed::fedkit
