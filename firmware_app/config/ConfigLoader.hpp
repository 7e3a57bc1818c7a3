#pragma once
// Reads an explorb YAML configuration into Options. Every key is optional (defaults stand); an
// unknown key, a value of the wrong type or out of range, or a file that is not valid YAML is an
// error whose text names the entry and what was expected. Nothing is applied on error.
#include <string>
#include <variant>

#include "firmware_app/config/Options.hpp"

namespace explorb::app {

struct ConfigError {
  std::string message;  // "FILE: realtime.prefault_heap_mib: expected an integer in 0..4096 (MiB), got \"lots\""
};

// `text` is YAML; `origin` names it in messages (the file path).
std::variant<Options, ConfigError> parseConfig(const std::string& text, const std::string& origin);
std::variant<Options, ConfigError> loadConfigFile(const std::string& path);

}  // namespace explorb::app
