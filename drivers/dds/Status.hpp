#pragma once
// DDS results as values: a Cyclone return code with its text. Never an exception.
#include <dds/dds.h>

#include <string>

namespace explorb::dds {

struct Status {
  dds_return_t code{DDS_RETCODE_OK};
  std::string context;  // what was being done, e.g. "create topic rt/scan"

  [[nodiscard]] bool ok() const noexcept { return code >= 0; }
  // "create topic rt/scan: Bad Parameter" (Cyclone's text for the code).
  [[nodiscard]] std::string message() const { return context + ": " + (ok() ? "ok" : dds_strretcode(code)); }
  static Status check(dds_return_t rc, std::string what) {
    return Status{rc < 0 ? rc : DDS_RETCODE_OK, std::move(what)};
  }
};

}  // namespace explorb::dds
