#pragma once
// Expedited SDO (CiA 301 7.2.4), the frames of both sides: the client (the master, at start-up)
// sends 0x600 + id, the server (the drive) answers 0x580 + id. Up to 4 data bytes, little-endian;
// anything else (segmented or block transfers) is answered with an abort by a server and is a
// protocol error for the client. Pure codecs: the client's and the server's state live elsewhere.
#include <cstdint>
#include <optional>

#include "drivers/can/protocol/Cia301.hpp"

namespace explorb::can::canopen {

// Abort codes used here (CiA 301 table 22).
enum class SdoAbort : std::uint32_t {
  Timeout = 0x05040000,         // SDO protocol timed out
  UnknownCommand = 0x05040001,  // client/server command specifier not valid or unknown
  ReadOnly = 0x06010002,        // attempt to write a read-only object
  NoObject = 0x06020000,        // object does not exist in the object dictionary
  LengthMismatch = 0x06070010,  // data type does not match, length of service parameter does not match
  NoSubIndex = 0x06090011,      // sub-index does not exist
  ValueRange = 0x06090030,      // invalid value for parameter
  General = 0x08000000,         // general error
};
[[nodiscard]] const char* describe(SdoAbort code) noexcept;

struct SdoAddress {
  std::uint16_t index{0};
  std::uint8_t subIndex{0};
  friend constexpr bool operator==(const SdoAddress&, const SdoAddress&) = default;
};

struct SdoRequest {
  enum class Kind : std::uint8_t { Download, Upload } kind{Kind::Upload};  // download = write to the server
  SdoAddress address;
  std::uint32_t value{0};  // download only
  std::uint8_t size{4};    // download only: 1..4 bytes
};

struct SdoResponse {
  enum class Kind : std::uint8_t { Downloaded, Uploaded, Aborted } kind{Kind::Aborted};
  SdoAddress address;
  std::uint32_t value{0};  // uploaded data, or the abort code
  std::uint8_t size{4};    // uploaded size (4 when the server did not say)
};

[[nodiscard]] CanFrame encodeRequest(NodeId server, const SdoRequest& r) noexcept;
// nullopt for a frame that is not a request to `server` or not an expedited one; `abort` is set
// when the server must answer with an abort (e.g. a segmented transfer) instead.
[[nodiscard]] std::optional<SdoRequest> decodeRequest(const CanFrame& f, NodeId server,
                                                      std::optional<SdoResponse>& abort) noexcept;
[[nodiscard]] CanFrame encodeResponse(NodeId server, const SdoResponse& r) noexcept;
[[nodiscard]] std::optional<SdoResponse> decodeResponse(const CanFrame& f, NodeId server) noexcept;

}  // namespace explorb::can::canopen
