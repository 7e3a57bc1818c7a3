#pragma once
// One time type everywhere: signed 64-bit nanoseconds (basalt's t_ns). Enough for 292 years.
#include <cstdint>

namespace explorb::rt {

using Nanos = std::int64_t;

inline constexpr Nanos kNanosPerMicro = 1'000;
inline constexpr Nanos kNanosPerMilli = 1'000'000;
inline constexpr Nanos kNanosPerSecond = 1'000'000'000;
// "Never": a deadline that is not due. Far enough from INT64_MAX that adding a period cannot overflow.
inline constexpr Nanos kNever = INT64_MAX / 2;

constexpr Nanos fromMillis(double ms) { return static_cast<Nanos>(ms * 1e6); }
constexpr Nanos fromSeconds(double s) { return static_cast<Nanos>(s * 1e9); }
constexpr double toMillis(Nanos t) { return static_cast<double>(t) * 1e-6; }
constexpr double toSeconds(Nanos t) { return static_cast<double>(t) * 1e-9; }

}  // namespace explorb::rt
