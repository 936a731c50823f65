#include "input_cache.hpp"

#include "avfed/clock/schedule.hpp"
#include "protocol_client.hpp"

namespace avfed::fedkit {

void InputCache::Add(InputSlot& slot, Transport& transport, const std::string& dds_topic, const EndpointQos& qos,
                     const std::function<void()>& notify) {
  Port p;
  p.slot = &slot;
  std::function<void()> on_data;
  if (notify)
    on_data = [notify, flag = p.dirty] {
      flag->store(true);
      notify();
    };
  p.reader = transport.CreateReader(dds_topic, *slot.type, qos, std::move(on_data));
  p.dds_topic = dds_topic;
  p.scratch.resize(slot.type->size);
  ports_.push_back(std::move(p));
}

void InputCache::Take(bool all) {
  for (auto& i : ports_) {
    if (!i.dirty->exchange(false) && !all) continue;
    while (i.reader->Take(i.scratch.data())) {
      const Instant t = i.slot->type->header(i.scratch.data())->instant;
      if (!i.cache.empty() && t <= i.cache.back().instant)
        throw FederateError("input '" + i.slot->topic + "': sample stamped " + std::to_string(t) + " arrived after " +
                            std::to_string(i.cache.back().instant));
      ++i.taken;
      std::vector<std::uint8_t> buf;
      if (!i.spare.empty()) {
        buf = std::move(i.spare.back());
        i.spare.pop_back();
      }
      buf.assign(i.scratch.begin(), i.scratch.end());
      i.cache.push_back({t, std::move(buf)});
    }
  }
}

bool InputCache::Resolve(Instant t) {
  for (auto& i : ports_) {
    const auto src = clock::Schedule::SourceInstant(t, i.producer_period, i.slot->timing);
    i.slot->current = nullptr;
    if (!src) continue;
    while (!i.cache.empty() && i.cache.front().instant < *src) {
      i.spare.push_back(std::move(i.cache.front().plain));
      i.cache.pop_front();
    }
    if (i.cache.empty() || i.cache.front().instant != *src) {
      if (!i.cache.empty() && i.cache.front().instant > *src)
        throw FederateError("input '" + i.slot->topic + "': sample for instant " + std::to_string(*src) +
                            " was skipped by its producer");
      missing_input_ = static_cast<std::size_t>(&i - ports_.data());
      missing_instant_ = *src;
      return false;
    }
    i.slot->current = i.cache.front().plain.data();
  }
  return true;
}

std::string InputCache::Missing() const {
  if (missing_input_ >= ports_.size()) return "";
  return "input '" + ports_[missing_input_].slot->topic + "' instant " + std::to_string(missing_instant_);
}

}  // namespace avfed::fedkit
