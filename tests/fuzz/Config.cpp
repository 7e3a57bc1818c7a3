// Fuzzes the configuration loader (firmware_app/config/ConfigLoader): any text gives Options or a
// ConfigError with a message; nothing throws out of it. Seeds: the shipped explorb.yaml and
// explorb-sim.yaml.
#include <cstddef>
#include <cstdint>
#include <string>
#include <variant>

#include "firmware_app/config/ConfigLoader.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  const auto r = explorb::app::parseConfig(text, "fuzz.yaml");
  if (const auto* e = std::get_if<explorb::app::ConfigError>(&r); e != nullptr && e->message.empty()) __builtin_trap();
  return 0;
}
