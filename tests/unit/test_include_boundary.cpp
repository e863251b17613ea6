// models/ may include only the C++ standard library (minus I/O, threads, clocks and
// filesystem), Eigen, and its own headers (ARCHITECTURE.md, "Layout"). This test scans every
// source under models/ and fails on anything else; the fixture tests prove the scanner
// catches a forbidden include.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <regex>
#include <set>
#include <string>
#include <vector>

namespace {

namespace fs = std::filesystem;

struct Violation {
  std::string file;
  int line;
  std::string header;
  std::string reason;
};

// Standard headers a physics kernel may use.
const std::set<std::string>& allowed_std() {
  static const std::set<std::string> s{
      "algorithm", "array",   "bit",         "bitset",     "cassert",          "cfloat",
      "climits",   "cmath",   "compare",     "complex",    "concepts",         "cstddef",
      "cstdint",   "cstdlib", "cstring",     "functional", "initializer_list", "iterator",
      "limits",    "memory",  "numbers",     "numeric",    "optional",         "ratio",
      "span",      "string",  "string_view", "tuple",      "type_traits",      "utility",
      "variant",   "vector",  "cerrno",      "cfenv"};
  return s;
}

// Why a header is refused, for the message (anything not allowed is refused anyway).
std::string forbidden_reason(const std::string& h) {
  static const std::vector<std::pair<std::regex, std::string>> rules{
      {std::regex(
           R"(^(iostream|fstream|sstream|ostream|istream|iomanip|cstdio|stdio\.h|print|format|filesystem|unistd\.h|fcntl\.h)$)"),
       "I/O"},
      {std::regex(
           R"(^(thread|mutex|shared_mutex|condition_variable|future|semaphore|latch|barrier|stop_token|pthread\.h|tbb/.*|oneapi/.*)$)"),
       "threading"},
      {std::regex(R"(^(chrono|ctime|time\.h|sys/time\.h)$)"), "clocks"},
      {std::regex(R"(^(dds/.*|ddsc/.*|ddscxx/.*)$)"), "DDS"},
      {std::regex(R"(^(linux/can.*|sys/socket\.h|net/if\.h|netinet/.*)$)"), "CAN / sockets"},
      {std::regex(R"(^(hdf5.*|H5.*)$)"), "HDF5"},
      {std::regex(R"(^(spdlog/.*|fmt/.*|syslog\.h|glog/.*)$)"), "logging"},
      {std::regex(R"(^(toml.*|CLI/.*)$)"), "configuration / CLI"},
  };
  for (const auto& [re, why] : rules) {
    if (std::regex_match(h, re)) return why;
  }
  return "not Eigen, not an allowed standard header, not ringguard/models";
}

bool allowed(const std::string& header, bool quoted) {
  if (header.rfind("ringguard/models/", 0) == 0) return true;
  if (header.rfind("Eigen/", 0) == 0 || header.rfind("unsupported/Eigen/", 0) == 0) return true;
  if (quoted) return false;  // a quoted include must be one of ours
  return allowed_std().count(header) != 0;
}

std::vector<Violation> scan(const fs::path& root) {
  static const std::regex include_re(R"(^\s*#\s*include\s*([<"])([^>"]+)[>"])");
  std::vector<Violation> out;
  for (const auto& entry : fs::recursive_directory_iterator(root)) {
    if (!entry.is_regular_file()) continue;
    const auto ext = entry.path().extension().string();
    if (ext != ".hpp" && ext != ".cpp" && ext != ".h" && ext != ".cc" && ext != ".ipp") continue;
    std::ifstream in(entry.path());
    std::string line;
    int n = 0;
    while (std::getline(in, line)) {
      ++n;
      std::smatch m;
      if (!std::regex_search(line, m, include_re)) continue;
      const std::string header = m[2].str();
      if (!allowed(header, m[1].str() == "\"")) {
        out.push_back(
            {fs::relative(entry.path(), root).string(), n, header, forbidden_reason(header)});
      }
    }
  }
  return out;
}

std::string describe(const std::vector<Violation>& v) {
  std::string s;
  for (const auto& x : v) {
    s += "  " + x.file + ":" + std::to_string(x.line) + ": #include " + x.header + " (" + x.reason +
         ")\n";
  }
  return s;
}

const fs::path kSource{RINGGUARD_SOURCE_DIR};

TEST(IncludeBoundary, ModelsIncludeOnlyEigenAndTheStandardLibrary) {
  const auto root = kSource / "models";
  ASSERT_TRUE(fs::is_directory(root / "include" / "ringguard" / "models")) << root;
  const auto v = scan(root);
  EXPECT_TRUE(v.empty()) << "models/ must depend on Eigen only:\n" << describe(v);
}

TEST(IncludeBoundary, ScannerFlagsEveryForbiddenHeaderInTheFixture) {
  const auto v = scan(kSource / "tests" / "data" / "include_boundary" / "bad");
  std::set<std::string> reasons;
  for (const auto& x : v) reasons.insert(x.reason);
  EXPECT_EQ(v.size(), 8U) << describe(v);
  for (const char* r : {"I/O", "threading", "clocks", "DDS", "CAN / sockets", "HDF5", "logging"}) {
    EXPECT_EQ(reasons.count(r), 1U) << "no violation of kind " << r << " found:\n" << describe(v);
  }
}

TEST(IncludeBoundary, ScannerAcceptsPermittedHeaders) {
  const auto v = scan(kSource / "tests" / "data" / "include_boundary" / "good");
  EXPECT_TRUE(v.empty()) << describe(v);
}

}  // namespace
