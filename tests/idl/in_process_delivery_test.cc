// A writer and a reader in one process behave as two processes do: a reliable KEEP_ALL reader
// whose history is full holds the writer back only until the reader takes again, and Write()
// does not report a failure it did not have. Fast DDS 2.9.1 breaks both on its own: its
// intra-process delivery loses the writer's acknowledgement when the reader is full, so the
// writer stands still for a whole max_blocking_time (qos_profiles.xml turns it off), and its
// KEEP_ALL writer refuses a write the moment an acknowledgement it waited for comes
// (UntypedWriter::Write retries those).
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

  // Three times the reader's 64-chunk history, of full 300-step chunks. Write() returns false
  // only after max_blocking_time (1 s) without progress: a writer stuck behind a reader that
  // takes again.
  constexpr uint64_t kChunks = 192;
  std::atomic<int> failed_writes{0};
  std::atomic<uint64_t> failed_at{kChunks};
  std::thread writing([&] {
    wire::EpisodeChunk chunk = gw::testing::MakeEpisodeChunk(7, 300);
    for (uint64_t seq = 0; seq < kChunks && failed_writes < 3;) {
      chunk.chunk_seq(seq);
      if (writer.Write(chunk)) {
        ++seq;
      } else if (failed_writes++ == 0) {
        failed_at = seq;
      }
    }
  });
  // Not taking at first: the reader's history fills and the writer is held.
  std::this_thread::sleep_for(300ms);
  uint64_t received = 0;
  bool in_order = true;
  const auto give_up = Clock::now() + 30s;
  while (received < kChunks && failed_writes < 3 && Clock::now() < give_up) {
    reader.WaitForData(50ms);
    while (auto chunk = reader.TakeNext()) {
      in_order = in_order && chunk->chunk_seq() == received;
      ++received;
    }
  }
  writing.join();
  EXPECT_EQ(failed_writes, 0) << "write() gave up at chunk " << failed_at
                              << " while the reader was taking";
  EXPECT_EQ(received, kChunks);
  EXPECT_TRUE(in_order);
}

}  // namespace
