#pragma once
// The master's SDO client for one server (a drive): one expedited transfer at a time, with a
// timeout, the response matched by index and sub-index, aborts reported with their code.
// Start-up only (SPEC section 4): the real-time path never runs SDO.
#include <optional>

#include "drivers/can/protocol/Sdo.hpp"
#include "realtime/time/Time.hpp"

namespace explorb::can::canopen {

class SdoClient {
 public:
  enum class Status : std::uint8_t { Idle, Pending, Done, Aborted, TimedOut };

  SdoClient(NodeId server, rt::Nanos timeout) noexcept : server_(server), timeout_(timeout) {}

  // The frame to send for `r`; nullopt while another transfer is pending.
  [[nodiscard]] std::optional<CanFrame> start(const SdoRequest& r, rt::Nanos now) noexcept;
  // True when `f` completed the pending transfer (Done or Aborted).
  bool onFrame(const CanFrame& f) noexcept;
  // Applies the timeout: Pending becomes TimedOut once `now` passes the deadline.
  void poll(rt::Nanos now) noexcept;

  [[nodiscard]] Status status() const noexcept { return status_; }
  [[nodiscard]] const SdoResponse& response() const noexcept { return response_; }
  [[nodiscard]] rt::Nanos deadline() const noexcept { return deadline_; }
  [[nodiscard]] NodeId server() const noexcept { return server_; }
  [[nodiscard]] rt::Nanos timeout() const noexcept { return timeout_; }

 private:
  NodeId server_;
  rt::Nanos timeout_;
  Status status_{Status::Idle};
  SdoRequest request_;
  SdoResponse response_;
  rt::Nanos deadline_{0};
};

}  // namespace explorb::can::canopen
