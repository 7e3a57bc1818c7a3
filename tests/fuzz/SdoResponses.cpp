// Fuzzes the expedited SDO codec (drivers/can/protocol/Sdo) on both sides, over a sequence of
// frames (CanFrameInput.hpp): the client's decodeResponse and SdoClient::onFrame (the master at
// start-up, reading what a drive answers) and the server's decodeRequest (the emulated drives). A
// decoded size must be 1..4, an abort must come with no request, and a response the client takes
// must be for the pending address. Seeds: the project's encoders' frames (SeedWriter.cpp).
#include <cstddef>
#include <cstdint>
#include <optional>

#include "drivers/can/protocol/Sdo.hpp"
#include "drivers/can/protocol/SdoClient.hpp"
#include "tests/fuzz/CanFrameInput.hpp"

using namespace explorb::can;
using namespace explorb::can::canopen;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  constexpr NodeId kServer = 1;
  SdoClient client(kServer, 100'000'000);
  explorb::rt::Nanos now = 0;
  explorb::fuzz::forEachFrame(data, size, [&](const CanFrame& f) {
    now += 1'000'000;
    if (const auto r = decodeResponse(f, kServer)) {
      if (r->kind == SdoResponse::Kind::Uploaded && (r->size < 1 || r->size > 4)) __builtin_trap();
      if (r->kind == SdoResponse::Kind::Uploaded && r->size < 4 && (r->value >> (8 * r->size)) != 0) __builtin_trap();
      (void)describe(static_cast<SdoAbort>(r->value));
    }
    std::optional<SdoResponse> abort;
    if (const auto q = decodeRequest(f, kServer, abort)) {
      if (abort) __builtin_trap();
      if (q->size < 1 || q->size > 4) __builtin_trap();
    }
    // The client asks for what the frame's address names, so a fuzzed answer can match it.
    if (client.status() != SdoClient::Status::Pending) {
      SdoRequest request;
      request.kind = (f.data[0] & 1) != 0 ? SdoRequest::Kind::Download : SdoRequest::Kind::Upload;
      request.address = {static_cast<std::uint16_t>(f.data[1] | f.data[2] << 8), f.data[3]};
      request.size = static_cast<std::uint8_t>(1 + (f.data[4] & 3));
      if (!client.start(request, now)) __builtin_trap();
    }
    if (client.onFrame(f)) {
      if (client.status() != SdoClient::Status::Done && client.status() != SdoClient::Status::Aborted) __builtin_trap();
    }
    client.poll(now);
  });
  return 0;
}
