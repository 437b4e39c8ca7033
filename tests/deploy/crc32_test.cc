#include "deploy/runtime/crc32.h"

#include <gtest/gtest.h>

#include <string>

namespace {

TEST(Crc32, MatchesTheStandardCheckValue) {
  // The CRC-32/ISO-HDLC check value of "123456789" (zlib, PNG, Ethernet).
  const std::string text = "123456789";
  EXPECT_EQ(gw::deploy::Crc32(text.data(), text.size()), 0xCBF43926u);
  EXPECT_EQ(gw::deploy::Crc32(nullptr, 0), 0u);
}

TEST(Crc32, ContinuesAcrossPieces) {
  const std::string text = "123456789";
  const uint32_t first = gw::deploy::Crc32(text.data(), 4);
  EXPECT_EQ(gw::deploy::Crc32(text.data() + 4, text.size() - 4, first), 0xCBF43926u);
}

}  // namespace
