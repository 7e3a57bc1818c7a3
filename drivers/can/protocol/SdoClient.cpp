#include "drivers/can/protocol/SdoClient.hpp"

namespace explorb::can::canopen {

std::optional<CanFrame> SdoClient::start(const SdoRequest& r, rt::Nanos now) noexcept {
  if (status_ == Status::Pending) return std::nullopt;
  request_ = r;
  response_ = {};
  status_ = Status::Pending;
  deadline_ = now + timeout_;
  return encodeRequest(server_, r);
}

bool SdoClient::onFrame(const CanFrame& f) noexcept {
  if (status_ != Status::Pending) return false;
  const auto r = decodeResponse(f, server_);
  if (!r || !(r->address == request_.address)) return false;  // not ours, or a stale answer
  const bool kindFits = r->kind == SdoResponse::Kind::Aborted ||
                        (request_.kind == SdoRequest::Kind::Download) == (r->kind == SdoResponse::Kind::Downloaded);
  response_ = *r;
  if (!kindFits) {  // an upload answered as a download or the reverse: the server is confused
    response_ = {SdoResponse::Kind::Aborted, request_.address, static_cast<std::uint32_t>(SdoAbort::UnknownCommand), 4};
  }
  status_ = response_.kind == SdoResponse::Kind::Aborted ? Status::Aborted : Status::Done;
  return true;
}

void SdoClient::poll(rt::Nanos now) noexcept {
  if (status_ == Status::Pending && now > deadline_) {
    status_ = Status::TimedOut;
    response_ = {SdoResponse::Kind::Aborted, request_.address, static_cast<std::uint32_t>(SdoAbort::Timeout), 4};
  }
}

}  // namespace explorb::can::canopen
