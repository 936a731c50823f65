#include "avfed/fedkit/realtime.hpp"

#include <fcntl.h>
#include <sched.h>
#include <sys/mman.h>
#include <time.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>

#include "avfed/fedkit/log.hpp"

namespace avfed::fedkit {

std::int64_t MonotonicNs() {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<std::int64_t>(ts.tv_sec) * 1'000'000'000 + ts.tv_nsec;
}

void SleepUntilNs(std::int64_t due_ns) {
  timespec ts{};
  ts.tv_sec = static_cast<time_t>(due_ns / 1'000'000'000);
  ts.tv_nsec = static_cast<long>(due_ns % 1'000'000'000);
  while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, nullptr) == EINTR) {
  }
}

int DurationHistogram::Index(std::int64_t ns) {
  if (ns < kSub) return static_cast<int>(std::max<std::int64_t>(0, ns));
  const int e = 63 - __builtin_clzll(static_cast<unsigned long long>(ns));  // 2^e <= ns < 2^(e+1), e >= 4
  const int sub = static_cast<int>((ns >> (e - 4)) & (kSub - 1));
  return std::min(kBuckets - 1, (e - 3) * kSub + sub);
}

std::int64_t DurationHistogram::UpperBound(int index) {
  if (index < kSub) return index;
  const int e = index / kSub + 3;
  const std::int64_t width = std::int64_t{1} << (e - 4);
  return (kSub + index % kSub) * width + width - 1;
}

void DurationHistogram::Add(std::int64_t ns) {
  ns = std::max<std::int64_t>(0, ns);
  ++buckets_[static_cast<std::size_t>(Index(ns))];
  ++count_;
  max_ = std::max(max_, ns);
}

std::int64_t DurationHistogram::Quantile(double q) const {
  if (count_ == 0) return 0;
  const auto rank = static_cast<std::uint64_t>(std::max(1.0, std::ceil(q * static_cast<double>(count_))));
  std::uint64_t seen = 0;
  for (int i = 0; i < kBuckets; ++i) {
    seen += buckets_[static_cast<std::size_t>(i)];
    if (seen >= rank) return std::min(UpperBound(i), max_);
  }
  return max_;
}

std::string FormatDuration(std::int64_t ns) {
  char buf[32];
  if (ns < 1'000'000)
    std::snprintf(buf, sizeof buf, "%.1f us", static_cast<double>(ns) / 1e3);
  else
    std::snprintf(buf, sizeof buf, "%.3f ms", static_cast<double>(ns) / 1e6);
  return buf;
}

void ApplyRealtimeSettings(const std::string& who, const RealtimeSettings& settings, bool lock_memory_here) {
  if (settings.priority > 0) {
    sched_param sp{};
    sp.sched_priority = settings.priority;
    if (sched_setscheduler(0, SCHED_FIFO, &sp) != 0)
      log::Warning(who, "SCHED_FIFO priority " + std::to_string(settings.priority) + " refused (" +
                            std::strerror(errno) + "); running at normal priority");
  }
  if (settings.lock_memory && lock_memory_here && mlockall(MCL_CURRENT | MCL_FUTURE) != 0)
    log::Warning(who, std::string("mlockall refused (") + std::strerror(errno) + "); memory stays pageable");
}

std::unique_ptr<IdlePollRequest> IdlePollRequest::Acquire(std::string& why) {
  constexpr const char* kDevice = "/dev/cpu_dma_latency";
  const int fd = open(kDevice, O_WRONLY | O_CLOEXEC);
  if (fd < 0) {
    why = std::string(kDevice) + ": " + std::strerror(errno);
    return nullptr;
  }
  const std::int32_t zero_us = 0;
  if (write(fd, &zero_us, sizeof zero_us) != static_cast<ssize_t>(sizeof zero_us)) {
    why = std::string(kDevice) + ": writing 0: " + std::strerror(errno);
    close(fd);
    return nullptr;
  }
  return std::unique_ptr<IdlePollRequest>(new IdlePollRequest(fd));
}

IdlePollRequest::~IdlePollRequest() { close(fd_); }

void ApplyBatchScheduling(const std::string& who) {
  sched_param sp{};
  if (sched_setscheduler(0, SCHED_BATCH, &sp) != 0)
    log::Warning(who, std::string("SCHED_BATCH refused (") + std::strerror(errno) + "); running at normal scheduling");
}

}  // namespace avfed::fedkit
