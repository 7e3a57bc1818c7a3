#include "sim_bridge/simulator/world/SdfXml.hpp"

#include <cctype>
#include <charconv>
#include <cmath>
#include <numbers>
#include <string_view>

namespace explorb::sim::detail {

using tinyxml2::XMLElement;

std::vector<double> numbers(const char* text) {
  std::vector<double> out;
  const std::string_view s = text != nullptr ? std::string_view(text) : std::string_view();
  std::size_t i = 0;
  while (i < s.size()) {
    if (std::isspace(static_cast<unsigned char>(s[i])) != 0) {
      ++i;
      continue;
    }
    double v = 0;
    const auto [end, ec] = std::from_chars(s.data() + i, s.data() + s.size(), v);
    if (ec != std::errc() || !std::isfinite(v)) break;  // "nan" and "inf" are not a pose's or a size's numbers
    out.push_back(v);
    i = static_cast<std::size_t>(end - s.data());
  }
  return out;
}

const char* childText(const XMLElement& e, const char* name) {
  const XMLElement* c = e.FirstChildElement(name);
  return c != nullptr ? c->GetText() : nullptr;
}

Pose poseOf(const XMLElement& e) {
  const XMLElement* p = e.FirstChildElement("pose");
  if (p == nullptr) return {};
  const std::vector<double> v = numbers(p->GetText());
  const char* format = p->Attribute("rotation_format");
  if (v.size() == 7 && format != nullptr && std::string_view(format) == "quat_xyzw") {
    return Pose::fromXyzQuat(v[0], v[1], v[2], v[3], v[4], v[5], v[6]);
  }
  if (v.size() != 6) return {};
  const double k = p->BoolAttribute("degrees", false) ? std::numbers::pi / 180 : 1.0;
  return Pose::fromXyzRpy(v[0], v[1], v[2], v[3] * k, v[4] * k, v[5] * k);
}

std::array<float, 3> colourOf(const XMLElement& visual, std::array<float, 3> fallback) {
  const XMLElement* m = visual.FirstChildElement("material");
  const std::vector<double> c = numbers(m != nullptr ? childText(*m, "diffuse") : nullptr);
  if (c.size() < 3) return fallback;
  return {static_cast<float>(c[0]), static_cast<float>(c[1]), static_cast<float>(c[2])};
}

}  // namespace explorb::sim::detail
