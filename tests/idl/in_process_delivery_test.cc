// A writer and a reader in one process behave as two processes do: a reliable KEEP_ALL reader
// whose history is full holds the writer back only until the reader takes again. (Fast DDS
// 2.9.1's intra-process delivery lost the writer's acknowledgement instead, so each stall cost a
// whole max_blocking_time; qos_profiles.xml turns it off and says why.)
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <cstdint>
#include <thread>

#include "idl/dds/participant.h"
#include "tests/support/test_participant.h"
#include "tests/support/wire_samples.h"

namespace {

using namespace std::chrono_literals;
using Clock = std::chrono::steady_clock;
namespace wire = gw::rl::v2;

TEST(InProcessDelivery, AFullKeepAllReaderOnlyHoldsTheWriterUntilItTakesAgain) {
  gw::dds::Participant writer_side(gw::testing::TestParticipantOptions("in_process_writer"));
  gw::dds::Participant reader_side(gw::testing::TestParticipantOptions("in_process_reader"));
  auto writer = writer_side.MakeWriter<wire::EpisodeChunk>();
  auto reader = reader_side.MakeReader<wire::EpisodeChunk>();
  ASSERT_TRUE(writer.WaitForMatchedReaders(1, 10s));
  ASSERT_TRUE(reader.WaitForMatchedWriters(1, 10s));

  // Three times the reader's 64-chunk history, of full 300-step chunks. A write may return
  // false without having stalled: 2.9.1's KEEP_ALL writer that waited for an acknowledgement
  // refuses the sample the moment the acknowledgement comes (about one write in eight here),
  // and the next write of the same chunk goes through. A writer that is stuck fails the same
  // chunk again and again, a whole max_blocking_time (1 s) each time.
  constexpr uint64_t kChunks = 192;
  constexpr int kStuck = 3;  // failed writes in a row of one chunk
  std::atomic<int> failures_in_a_row{0};
  std::atomic<uint64_t> stuck_at{kChunks};
  std::thread writing([&] {
    wire::EpisodeChunk chunk = gw::testing::MakeEpisodeChunk(7, 300);
    for (uint64_t seq = 0; seq < kChunks;) {
      chunk.chunk_seq(seq);
      if (writer.Write(chunk)) {
        ++seq;
        failures_in_a_row = 0;
      } else if (++failures_in_a_row == kStuck) {
        stuck_at = seq;
        return;
      }
    }
  });
  // Not taking at first: the reader's history fills and the writer is held.
  std::this_thread::sleep_for(300ms);
  uint64_t received = 0;
  bool in_order = true;
  const auto give_up = Clock::now() + 30s;
  while (received < kChunks && stuck_at == kChunks && Clock::now() < give_up) {
    reader.WaitForData(50ms);
    while (auto chunk = reader.TakeNext()) {
      in_order = in_order && chunk->chunk_seq() == received;
      ++received;
    }
  }
  writing.join();
  EXPECT_EQ(stuck_at, kChunks) << "the writer failed chunk " << stuck_at << " " << kStuck
                               << " times in a row while the reader was taking";
  EXPECT_EQ(received, kChunks);
  EXPECT_TRUE(in_order);
}

}  // namespace
