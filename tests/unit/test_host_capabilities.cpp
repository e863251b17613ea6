// The probe against what the kernel itself publishes in /proc/self.
#include <gtest/gtest.h>

#include <fstream>
#include <sstream>
#include <string>

#include "ringguard/rt/host_capabilities.hpp"

namespace {

// Counts CPUs in a list like "0-3,6,8-9".
int count_cpu_list(const std::string& list) {
  int n = 0;
  std::stringstream ss(list);
  std::string part;
  while (std::getline(ss, part, ',')) {
    const auto dash = part.find('-');
    if (dash == std::string::npos) {
      ++n;
    } else {
      n += std::stoi(part.substr(dash + 1)) - std::stoi(part.substr(0, dash)) + 1;
    }
  }
  return n;
}

std::string proc_field(const char* file, const std::string& key) {
  std::ifstream in(file);
  std::string line;
  while (std::getline(in, line)) {
    if (line.rfind(key, 0) == 0) return line.substr(key.size());
  }
  return {};
}

TEST(HostCapabilities, AgreesWithProcSelf) {
  const auto c = ringguard::rt::probe_host_capabilities();
  std::string cpus = proc_field("/proc/self/status", "Cpus_allowed_list:");
  cpus.erase(0, cpus.find_first_not_of(" \t"));
  ASSERT_FALSE(cpus.empty());
  EXPECT_EQ(c.cpu_count, count_cpu_list(cpus));

  // "Max locked memory  <soft> <hard> bytes"
  std::stringstream mem(proc_field("/proc/self/limits", "Max locked memory"));
  std::string soft;
  mem >> soft;
  if (soft == "unlimited") {
    EXPECT_EQ(c.memlock_limit_bytes, -1);
  } else {
    EXPECT_EQ(c.memlock_limit_bytes, std::stoll(soft));
  }
  std::stringstream rt(proc_field("/proc/self/limits", "Max realtime priority"));
  rt >> soft;
  EXPECT_EQ(c.rtprio_limit, soft == "unlimited" ? -1 : std::stoll(soft));
  // Linux's SCHED_FIFO range is 1–99 (sched(7)).
  EXPECT_EQ(c.fifo_priority_min, 1);
  EXPECT_EQ(c.fifo_priority_max, 99);
}

}  // namespace
