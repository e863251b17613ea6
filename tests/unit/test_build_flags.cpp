// No -ffast-math (or anything that implies it) in models/ and rt/ (STYLE.md habit 7).
// Reads the compile commands CMake exported for this very build.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace {

TEST(BuildFlags, NoFastMathInModelsOrRt) {
  const std::filesystem::path db =
      std::filesystem::path(RINGGUARD_BINARY_DIR) / "compile_commands.json";
  std::ifstream in(db);
  ASSERT_TRUE(in) << "cannot read " << db << " (CMAKE_EXPORT_COMPILE_COMMANDS is ON)";
  std::stringstream ss;
  ss << in.rdbuf();
  const std::string text = ss.str();
  // compile_commands.json holds one object per translation unit with "command" and "file".
  int checked = 0;
  for (std::size_t pos = 0; (pos = text.find("\"command\"", pos)) != std::string::npos; ++pos) {
    const std::size_t end = text.find('}', pos);
    const std::string entry = text.substr(pos, end - pos);
    const bool ours = entry.find("/models/src/") != std::string::npos ||
                      entry.find("/rt/src/") != std::string::npos;
    if (!ours) continue;
    ++checked;
    for (const char* bad : {"-ffast-math", "-Ofast", "-funsafe-math-optimizations",
                            "-ffinite-math-only", "-fassociative-math"}) {
      EXPECT_EQ(entry.find(bad), std::string::npos) << bad << " in: " << entry;
    }
  }
  EXPECT_GE(checked, 2) << "found no models/ or rt/ translation units in " << db;
}

}  // namespace
