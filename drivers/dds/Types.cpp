#include "drivers/dds/Types.hpp"

#include <cstring>
#include <string>

namespace explorb::dds {

const dds_topic_descriptor_t* descriptorForType(std::string_view typeName) noexcept {
  static const dds_topic_descriptor_t* const all[] = {
      TypeTraits<Image>::descriptor(),       TypeTraits<CameraInfo>::descriptor(),
      TypeTraits<LaserScan>::descriptor(),   TypeTraits<OccupancyGrid>::descriptor(),
      TypeTraits<PoseStamped>::descriptor(), TypeTraits<Twist>::descriptor(),
      TypeTraits<Clock>::descriptor(),       TypeTraits<State>::descriptor(),
      TypeTraits<PoseGraph>::descriptor(),   TypeTraits<Frontiers>::descriptor(),
      TypeTraits<Timing>::descriptor(),      TypeTraits<Health>::descriptor(),
      TypeTraits<Command>::descriptor()};
  for (const dds_topic_descriptor_t* d : all) {
    if (typeName == d->m_typename) return d;
  }
  return nullptr;
}

std::string rosTypeName(std::string_view ddsTypeName) {
  std::string s(ddsTypeName);
  const std::string mangled = "::msg::dds_::";
  if (const auto at = s.find(mangled); at != std::string::npos) s.replace(at, mangled.size(), "/msg/");
  if (!s.empty() && s.back() == '_') s.pop_back();
  return s;
}

}  // namespace explorb::dds
