#include "drivers/can/protocol/Sdo.hpp"

namespace explorb::can::canopen {
namespace {

// Command specifiers: byte 0, bits 7..5.
constexpr std::uint8_t kDownloadRequest = 1, kUploadRequest = 2;    // client
constexpr std::uint8_t kUploadResponse = 2, kDownloadResponse = 3;  // server
constexpr std::uint8_t kAbort = 4;
constexpr std::uint8_t kExpedited = 0x02, kSizeGiven = 0x01;

CanFrame sdoFrame(std::uint32_t cobId, std::uint8_t command, SdoAddress a, std::uint32_t data) noexcept {
  CanFrame f;
  f.id = cobId;
  f.len = 8;
  f.data[0] = command;
  putU16(&f.data[1], a.index);
  f.data[3] = a.subIndex;
  putU32(&f.data[4], data);
  return f;
}

SdoAddress addressOf(const CanFrame& f) noexcept { return {getU16(&f.data[1]), f.data[3]}; }

std::uint32_t truncated(std::uint32_t v, std::uint8_t size) noexcept {
  return size >= 4 ? v : v & ((std::uint32_t{1} << (8 * size)) - 1);
}

}  // namespace

const char* describe(SdoAbort code) noexcept {
  switch (code) {
    case SdoAbort::Timeout:
      return "SDO protocol timed out";
    case SdoAbort::UnknownCommand:
      return "command specifier not valid or unknown";
    case SdoAbort::ReadOnly:
      return "attempt to write a read-only object";
    case SdoAbort::NoObject:
      return "object does not exist in the object dictionary";
    case SdoAbort::LengthMismatch:
      return "length of service parameter does not match";
    case SdoAbort::NoSubIndex:
      return "sub-index does not exist";
    case SdoAbort::ValueRange:
      return "invalid value for parameter";
    case SdoAbort::General:
      return "general error";
  }
  return "unknown abort code";
}

CanFrame encodeRequest(NodeId server, const SdoRequest& r) noexcept {
  if (r.kind == SdoRequest::Kind::Upload) return sdoFrame(kSdoRx + server, kUploadRequest << 5, r.address, 0);
  const std::uint8_t size = r.size >= 1 && r.size <= 4 ? r.size : 4;
  const auto n = static_cast<std::uint8_t>(4 - size);
  return sdoFrame(kSdoRx + server, static_cast<std::uint8_t>(kDownloadRequest << 5 | n << 2 | kExpedited | kSizeGiven),
                  r.address, truncated(r.value, size));
}

std::optional<SdoRequest> decodeRequest(const CanFrame& f, NodeId server, std::optional<SdoResponse>& abort) noexcept {
  abort.reset();
  const auto node = nodeOf(f, kSdoRx);
  if (!node || *node != server || f.len != 8) return std::nullopt;
  const std::uint8_t cmd = f.data[0];
  const SdoAddress a = addressOf(f);
  switch (cmd >> 5) {
    case kDownloadRequest: {
      if ((cmd & kExpedited) == 0) break;  // segmented: not served
      const auto size = static_cast<std::uint8_t>((cmd & kSizeGiven) != 0 ? 4 - ((cmd >> 2) & 0x03) : 4);
      return SdoRequest{SdoRequest::Kind::Download, a, truncated(getU32(&f.data[4]), size), size};
    }
    case kUploadRequest:
      return SdoRequest{SdoRequest::Kind::Upload, a, 0, 4};
    case kAbort:
      return std::nullopt;  // the client gave up: nothing to answer
    default:
      break;
  }
  abort = SdoResponse{SdoResponse::Kind::Aborted, a, static_cast<std::uint32_t>(SdoAbort::UnknownCommand), 4};
  return std::nullopt;
}

CanFrame encodeResponse(NodeId server, const SdoResponse& r) noexcept {
  switch (r.kind) {
    case SdoResponse::Kind::Downloaded:
      return sdoFrame(kSdoTx + server, kDownloadResponse << 5, r.address, 0);
    case SdoResponse::Kind::Uploaded: {
      const std::uint8_t size = r.size >= 1 && r.size <= 4 ? r.size : 4;
      const auto n = static_cast<std::uint8_t>(4 - size);
      return sdoFrame(kSdoTx + server,
                      static_cast<std::uint8_t>(kUploadResponse << 5 | n << 2 | kExpedited | kSizeGiven), r.address,
                      truncated(r.value, size));
    }
    case SdoResponse::Kind::Aborted:
      break;
  }
  return sdoFrame(kSdoTx + server, kAbort << 5, r.address, r.value);
}

std::optional<SdoResponse> decodeResponse(const CanFrame& f, NodeId server) noexcept {
  const auto node = nodeOf(f, kSdoTx);
  if (!node || *node != server || f.len != 8) return std::nullopt;
  const std::uint8_t cmd = f.data[0];
  const SdoAddress a = addressOf(f);
  switch (cmd >> 5) {
    case kDownloadResponse:
      return SdoResponse{SdoResponse::Kind::Downloaded, a, 0, 0};
    case kUploadResponse: {
      if ((cmd & kExpedited) == 0) {  // the server starts a segmented upload: more than 4 bytes
        return SdoResponse{SdoResponse::Kind::Aborted, a, static_cast<std::uint32_t>(SdoAbort::LengthMismatch), 4};
      }
      const auto size = static_cast<std::uint8_t>((cmd & kSizeGiven) != 0 ? 4 - ((cmd >> 2) & 0x03) : 4);
      return SdoResponse{SdoResponse::Kind::Uploaded, a, truncated(getU32(&f.data[4]), size), size};
    }
    case kAbort:
      return SdoResponse{SdoResponse::Kind::Aborted, a, getU32(&f.data[4]), 4};
    default:
      return std::nullopt;
  }
}

}  // namespace explorb::can::canopen
