#include "drivers/can/device/DriveRestart.hpp"

namespace explorb::can {

using canopen::SdoClient;

DriveRestart::DriveRestart(canopen::NodeId node, const DriveSetupOptions& o) noexcept
    : node_(node), steps_(setupSteps(o)), attempts_(o.attempts), client_(node, o.sdoTimeout) {}

void DriveRestart::begin() noexcept {
  client_ = SdoClient(node_, client_.timeout());
  status_ = Status::Working;
  step_ = 0;
  tries_ = 0;
  sent_ = false;
  failedObject_ = 0;
}

bool DriveRestart::onFrame(const CanFrame& f) noexcept { return active() && client_.onFrame(f); }

DriveRestart::Status DriveRestart::cycle(rt::Nanos now, FrameBuffer& out) noexcept {
  if (!active()) return status_;
  if (sent_) {  // the current step's answer
    const SetupStep& step = steps_[step_];
    client_.poll(now);
    const SdoClient::Status s = client_.status();
    if (s == SdoClient::Status::Pending) return status_;
    if (s == SdoClient::Status::Done && step.check(client_.response().value) == nullptr) {
      ++step_;
      tries_ = 0;
    } else if (s != SdoClient::Status::TimedOut || tries_ >= attempts_) {  // refused, wrong, or never answered
      failedObject_ = step.request.address.index;
      status_ = Status::Failed;
      return status_;
    }
    sent_ = false;  // the next step's request, or this one's again, goes out now
  }
  if (step_ == steps_.size()) {  // every step done: start the drive (the base enables it afterwards)
    out.push(canopen::nmtCommand(canopen::NmtCommand::Start, node_));
    status_ = Status::Done;
    return status_;
  }
  if (const auto frame = client_.start(steps_[step_].request, now)) {
    out.push(*frame);
    sent_ = true;
    ++tries_;
  }
  return status_;
}

}  // namespace explorb::can
