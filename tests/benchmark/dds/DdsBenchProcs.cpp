// explorb-bench-dds: starting, reaping and capturing the output of child processes (fork + exec).
#include <signal.h>
#include <sys/resource.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <ctime>

#include "realtime/time/Clock.hpp"
#include "tests/benchmark/dds/DdsBench.hpp"

namespace explorb::bench {
namespace {

bool spawn(Child& c, const std::string& uri) {
  c.out = std::tmpfile();
  if (c.out == nullptr) return false;
  std::fflush(stdout);
  c.pid = fork();
  if (c.pid < 0) return false;
  if (c.pid == 0) {
    dup2(fileno(c.out), STDOUT_FILENO);
    if (c.ddsperfEnv) setenv("CYCLONEDDS_URI", uri.c_str(), 1);
    std::vector<char*> args;
    for (std::string& s : c.argv) args.push_back(s.data());
    args.push_back(nullptr);
    execvp(args[0], args.data());
    std::fprintf(stderr, "explorb-bench-dds: cannot run %s: %s\n", args[0], std::strerror(errno));
    _exit(127);
  }
  return true;
}

}  // namespace

bool runAll(std::vector<Child>& cs, double deadlineSeconds, const std::string& uri) {
  for (Child& c : cs) {
    if (!spawn(c, uri)) {
      std::fprintf(stderr, "explorb-bench-dds: cannot start %s\n", c.name.c_str());
      for (Child& o : cs) {
        if (o.pid > 0) kill(o.pid, SIGKILL);
      }
      for (Child& o : cs) {
        if (o.pid > 0) waitpid(o.pid, nullptr, 0);
      }
      return false;
    }
  }
  const rt::Nanos deadline = rt::monotonicNow() + static_cast<rt::Nanos>(deadlineSeconds * 1e9);
  for (;;) {
    bool all = true;
    const rt::Nanos now = rt::monotonicNow();
    for (Child& c : cs) {
      if (c.done) continue;
      int st = 0;
      rusage ru{};
      if (wait4(c.pid, &st, WNOHANG, &ru) == c.pid) {
        c.done = true;
        c.status = st;
        c.exitedAt = now;
        c.cpu = static_cast<double>(ru.ru_utime.tv_sec + ru.ru_stime.tv_sec) +
                1e-6 * static_cast<double>(ru.ru_utime.tv_usec + ru.ru_stime.tv_usec);
        continue;
      }
      all = false;
      if (now > deadline) {
        kill(c.pid, SIGKILL);
        c.killed = true;
      } else if (c.stopAfter >= 0 && !c.interrupted && cs[static_cast<std::size_t>(c.stopAfter)].done &&
                 now - cs[static_cast<std::size_t>(c.stopAfter)].exitedAt > 1500 * rt::kNanosPerMilli) {
        kill(c.pid, SIGINT);
        c.interrupted = true;
      }
    }
    if (all) return true;
    const timespec ts{0, 20'000'000};
    nanosleep(&ts, nullptr);
  }
}

std::vector<std::string> lines(const Child& c) {
  std::vector<std::string> out;
  if (c.out == nullptr) return out;
  std::rewind(c.out);
  char buf[1024];
  while (std::fgets(buf, sizeof buf, c.out) != nullptr) out.emplace_back(buf);
  return out;
}

}  // namespace explorb::bench
