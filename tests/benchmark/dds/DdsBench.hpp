#pragma once
// Shared by the parts of explorb-bench-dds (what is measured: see the header of DdsBench.cpp).
#include <sys/types.h>
#include <sys/wait.h>

#include <cstdint>
#include <cstdio>
#include <string>
#include <vector>

#include "realtime/time/Time.hpp"

namespace explorb::bench {

inline constexpr const char* kColorTopic = "rt/camera/color/image_raw";
inline constexpr const char* kDepthTopic = "rt/camera/depth/image_raw";
inline constexpr std::uint32_t kWidth = 640;
inline constexpr std::uint32_t kHeight = 480;
inline constexpr std::uint32_t kColorBytes = kWidth * kHeight * 3;  // rgb8:  921,600 B
inline constexpr std::uint32_t kDepthBytes = kWidth * kHeight * 2;  // 16UC1: 614,400 B
inline constexpr double kRateHz = 30.0;

struct RoleArgs {
  std::uint32_t domain{150};
  double seconds{10};
  int only{-1};  // diagnostic: -1 both streams, 0 colour only, 1 depth only
};

// Hidden child modes (`--role sender|receiver`). Both print `key value` lines on stdout for the
// parent to parse; errors go to stderr. Exit 0 on success.
//   sender:   `sent N`, `window_s S`, `cpu_s C`
//   receiver: `L <0 color|1 depth> <frame> <latency_ns>` per sample, `rejected N`, `dds_lost N`,
//             `window_s S`, `cpu_s C`
int runSender(const RoleArgs& a);
int runReceiver(const RoleArgs& a);

// A child process of the parent (DdsBenchProcs.cpp); its stdout goes to a temporary file.
struct Child {
  std::string name;
  std::vector<std::string> argv;
  bool ddsperfEnv{false};
  int stopAfter{-1};  // index of the child whose exit makes us SIGINT this one 1.5 s later
  pid_t pid{-1};
  std::FILE* out{nullptr};
  bool done{false}, killed{false}, interrupted{false};
  int status{0};
  double cpu{0};
  rt::Nanos exitedAt{0};
  [[nodiscard]] bool exitedOk() const { return done && !killed && WIFEXITED(status) && WEXITSTATUS(status) == 0; }
};

// Starts all children (ddsperf ones with CYCLONEDDS_URI = uri) and reaps them, recording wait4's
// rusage; SIGKILL at the deadline. False if one could not be started.
bool runAll(std::vector<Child>& cs, double deadlineSeconds, const std::string& uri);
// The child's captured stdout, line by line.
std::vector<std::string> lines(const Child& c);

}  // namespace explorb::bench
