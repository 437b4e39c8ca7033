// Twenty participants in twenty processes on one host discover each other over the loopback
// profile. With Fast DDS's default initial-peer range (4) only participant ids 0-3 are probed
// and the fifth process onwards stays alone; the profile raises the range.
#include <gtest/gtest.h>

#include <chrono>
#include <memory>
#include <vector>

#include "tests/support/child_process.h"

namespace {

using namespace std::chrono_literals;
namespace t = gw::testing;

TEST(Discovery, TwentyProcessesOnOneHostAllFindEachOther) {
  constexpr int kProcesses = 20;
  const std::string dir = t::MakeTempDir("discovery");
  std::vector<std::unique_ptr<t::ChildProcess>> peers;
  for (int i = 0; i < kProcesses; ++i) {
    peers.push_back(std::make_unique<t::ChildProcess>(
        std::vector<std::string>{t::ExecutableDir() + "/gw-wire-peer", "discover", "--domain",
                                 std::to_string(t::TestDomain()), "--expect",
                                 std::to_string(kProcesses - 1), "--name",
                                 "peer" + std::to_string(i), "--seconds", "120"},
        dir + "/peer" + std::to_string(i) + ".txt"));
  }
  const auto deadline = std::chrono::steady_clock::now() + 90s;
  for (int i = 0; i < kProcesses; ++i) {
    const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(
        deadline - std::chrono::steady_clock::now());
    EXPECT_TRUE(peers[i]->WaitForOutput("discovered " + std::to_string(kProcesses - 1),
                                        std::max(left, 1ms)))
        << "peer" << i << " did not see all others: " << peers[i]->Output();
  }
  for (auto& peer : peers) peer->Signal(SIGTERM);
  for (int i = 0; i < kProcesses; ++i) {
    EXPECT_EQ(peers[i]->WaitExit(20s), 0) << "peer" << i << ": " << peers[i]->Output();
  }
}

}  // namespace
