// CRC-8 SAE J1850 against its published check value and the AUTOSAR CRC library examples,
// and against an independent bit-at-a-time implementation on random data.
#include <gtest/gtest.h>

#include <array>
#include <cstdint>
#include <vector>

#include "ringguard/bus/e2e.hpp"
#include "rng.hpp"

namespace {

using ringguard::bus::CounterCheck;
using ringguard::bus::crc8_sae_j1850;

std::uint8_t crc_bitwise(const std::vector<std::uint8_t>& data) {
  unsigned crc = 0xFF;
  for (std::uint8_t byte : data) {
    for (int bit = 7; bit >= 0; --bit) {
      const unsigned in = (byte >> bit) & 1U;
      const unsigned top = (crc >> 7) & 1U;
      crc = (crc << 1) & 0xFFU;
      if ((top ^ in) != 0U) crc ^= 0x1DU;
    }
  }
  return static_cast<std::uint8_t>(crc ^ 0xFFU);
}

TEST(Crc8SaeJ1850, PublishedCheckValue) {
  const std::vector<std::uint8_t> check{'1', '2', '3', '4', '5', '6', '7', '8', '9'};
  EXPECT_EQ(crc8_sae_j1850(check), 0x4B);
}

TEST(Crc8SaeJ1850, AutosarExamples) {
  struct Case {
    std::vector<std::uint8_t> data;
    std::uint8_t crc;
  };
  const std::vector<Case> cases{
      {{0x00, 0x00, 0x00, 0x00}, 0x59},
      {{0xF2, 0x01, 0x83}, 0x37},
      {{0x0F, 0xAA, 0x00, 0x55}, 0x79},
      {{0x00, 0xFF, 0x55, 0x11}, 0xB8},
      {{0x33, 0x22, 0x55, 0xAA, 0xBB, 0xCC, 0xDD, 0xEE, 0xFF}, 0xCB},
      {{0x92, 0x6B, 0x55}, 0x8C},
      {{0xFF, 0xFF, 0xFF, 0xFF}, 0x74},
  };
  for (const auto& c : cases) EXPECT_EQ(crc8_sae_j1850(c.data), c.crc);
}

TEST(Crc8SaeJ1850, MatchesBitwiseReferenceOnRandomPayloads) {
  auto rng = ringguard::test::test_rng();
  for (int n = 0; n < 500; ++n) {
    std::vector<std::uint8_t> data(rng() % 65);
    for (auto& b : data) b = static_cast<std::uint8_t>(rng());
    ASSERT_EQ(crc8_sae_j1850(data), crc_bitwise(data)) << "length " << data.size();
  }
}

TEST(AliveCounter, WrapsAndClassifiesSteps) {
  EXPECT_EQ(ringguard::bus::next_alive_counter(14), 15);
  EXPECT_EQ(ringguard::bus::next_alive_counter(15), 0);
  EXPECT_EQ(ringguard::bus::check_alive_counter(15, 0, 3), CounterCheck::kOk);
  EXPECT_EQ(ringguard::bus::check_alive_counter(7, 7, 3), CounterCheck::kRepeated);
  EXPECT_EQ(ringguard::bus::check_alive_counter(14, 1, 3), CounterCheck::kLost);
  EXPECT_EQ(ringguard::bus::check_alive_counter(14, 2, 3), CounterCheck::kJump);
  EXPECT_EQ(ringguard::bus::check_alive_counter(3, 2, 15), CounterCheck::kLost);
}

}  // namespace
