// An in-memory `Transport`: the participants of one process share a bus and see each other's
// topics per partition, with the DDS semantics the clock protocol relies on (reliable KEEP_ALL or
// KEEP_LAST, transient-local history replayed to late readers, matched counts, data callbacks on a
// thread of the receiving participant). It runs the master and federates as threads of one test.
#pragma once
#include <memory>

#include "avfed/fedkit/transport.hpp"

namespace avfed::fedkit {

class MemoryBus;

std::shared_ptr<MemoryBus> MakeMemoryBus();

// A participant on `bus`, in `config.partition` (the other ParticipantConfig fields are ignored).
// Its endpoints must be destroyed before it, as with DDS.
std::unique_ptr<Transport> MakeMemoryTransport(std::shared_ptr<MemoryBus> bus, const ParticipantConfig& config);

}  // namespace avfed::fedkit
