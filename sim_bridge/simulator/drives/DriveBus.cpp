#include "sim_bridge/simulator/drives/DriveBus.hpp"

#include <algorithm>

namespace explorb::sim::drives {

EmulatedDrive* DriveBus::add(const DriveParams& params, rt::Nanos start) noexcept {
  if (count_ == kMaxDrives || !can::canopen::validNode(params.node) || drive(params.node) != nullptr) return nullptr;
  return &drives_[count_++].emplace(params, start);
}

EmulatedDrive* DriveBus::drive(can::canopen::NodeId node) noexcept {
  for (std::size_t i = 0; i < count_; ++i) {
    if (drives_[i]->node() == node) return &*drives_[i];
  }
  return nullptr;
}

const EmulatedDrive* DriveBus::drive(can::canopen::NodeId node) const noexcept {
  for (std::size_t i = 0; i < count_; ++i) {
    if (drives_[i]->node() == node) return &*drives_[i];
  }
  return nullptr;
}

void DriveBus::flush() noexcept {
  for (const can::CanFrame& f : out_) {
    if (transport_.send(f)) {
      ++counters_.framesOut;
    } else {
      ++counters_.sendDropped;
    }
  }
  out_.clear();
  counters_.bufferOverflow += out_.overflows() - overflowSeen_;
  overflowSeen_ = out_.overflows();
}

rt::Nanos DriveBus::step(rt::Nanos now) noexcept {
  can::CanFrame frame;
  std::size_t taken = 0;
  while (taken < kMaxFramesPerStep && transport_.receive(frame, 0)) {
    ++taken;
    ++counters_.framesIn;
    for (std::size_t i = 0; i < count_; ++i) {
      drives_[i]->onFrame(frame, now, out_);
      flush();
    }
  }
  rt::Nanos wake = taken == kMaxFramesPerStep ? now : rt::kNever;
  for (std::size_t i = 0; i < count_; ++i) {
    wake = std::min(wake, drives_[i]->poll(now, out_));
    flush();
  }
  return wake;
}

}  // namespace explorb::sim::drives
