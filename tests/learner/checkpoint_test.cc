// Checkpoints: a round trip restores every piece of learner state; a run restored from a
// checkpoint and fed the same episodes makes bit-identical updates to one that never stopped;
// truncated, corrupt, foreign and mismatched files are refused with errors that say why; a
// resumed run passes over a damaged newest checkpoint to the previous one; a full disk during
// a checkpoint leaves the last good one intact and training going on.
#include "learner/learning/checkpoint.h"

#include <gtest/gtest.h>

#include <fstream>

#include "learner/learning/run_progress.h"
#include "learner/run/run_directory.h"
#include "tests/learner/learner_test_config.h"
#include "tests/support/child_process.h"
#include "tests/support/small_disk.h"

namespace gw::learner {
namespace {

const EpisodeDims kDims{4, 2, 2, 2};

Episode RandomEpisode(std::mt19937_64* rng, int transitions) {
  std::uniform_real_distribution<float> u(-1, 1);
  const auto fill = [&](int rows, int cols) {
    MatrixF m(rows, cols);
    for (Eigen::Index i = 0; i < m.size(); ++i) m.data()[i] = u(*rng);
    return m;
  };
  Episode e;
  e.observations = fill(4, transitions + 1);
  e.achieved_goals = fill(2, transitions + 1);
  e.achieved_goal_inputs = e.achieved_goals;
  e.actions = fill(2, transitions);
  e.goal = fill(2, 1).col(0);
  e.goal_input = e.goal;
  return e;
}

gw::config::LearnerConfig Config() {
  gw::config::LearnerConfig c = gw::testing::ToyLearnerConfig(20);
  c.mutable_task()->set_success_radius_mm(0.2);
  c.mutable_replay()->set_capacity(2000);
  c.mutable_replay()->set_min_size_to_sample(50);
  c.mutable_ddpg()->set_batch_size(32);
  c.mutable_ddpg()->set_target_update_every_updates(3);
  c.mutable_ddpg()->set_learning_rate_decay_per_update(0.999);
  c.mutable_rate_limiter()->set_samples_per_insert(4);
  c.mutable_rate_limiter()->set_error_buffer(1e6);
  c.set_publish_weights_every_updates(5);
  return c;
}

std::unique_ptr<Learner> MakeLearner() {
  return std::make_unique<Learner>(Config(), kDims, VectorF::Constant(2, -3),
                                   VectorF::Constant(2, 3));
}

void Feed(Learner* learner, std::mt19937_64* rng, int episodes, int updates) {
  for (int i = 0; i < episodes; ++i) {
    const Episode e = RandomEpisode(rng, 10 + i % 7);
    ASSERT_TRUE(learner->AdmitInsert(e.transitions(), std::chrono::milliseconds(100)));
    ASSERT_EQ(learner->Ingest(e), "");
  }
  for (int i = 0; i < updates; ++i) {
    ASSERT_TRUE(learner->Update(std::chrono::milliseconds(100)).has_value()) << "update " << i;
  }
}

TEST(Checkpoint, ResumeGivesExactlyTheUninterruptedUpdates) {
  const std::filesystem::path dir(gw::testing::MakeTempDir("checkpoint"));
  std::mt19937_64 data_rng(11);
  auto original = MakeLearner();
  Feed(original.get(), &data_rng, 12, 40);
  checkpoint::Progress progress;
  progress.set_training_episodes(12);
  WriteCheckpointFile(CaptureCheckpoint(*original, progress, true), dir / "a.gwck");
  std::mt19937_64 data_rng_copy = data_rng;

  // Uninterrupted: more episodes and updates.
  Feed(original.get(), &data_rng, 6, 60);

  // Restored from the file into a fresh learner (other initial weights: seed differs).
  gw::config::LearnerConfig other = Config();
  other.set_seed(999);
  Learner restored(other, kDims, VectorF::Constant(2, -3), VectorF::Constant(2, 3));
  const checkpoint::Checkpoint c = ReadCheckpointFile(dir / "a.gwck");
  EXPECT_EQ(c.progress().training_episodes(), 12);
  RestoreCheckpoint(c, &restored);
  Feed(&restored, &data_rng_copy, 6, 60);

  EXPECT_EQ(restored.ddpg().actor().parameters(), original->ddpg().actor().parameters());
  EXPECT_EQ(restored.ddpg().critic().parameters(), original->ddpg().critic().parameters());
  EXPECT_EQ(restored.ddpg().actor_target().parameters(),
            original->ddpg().actor_target().parameters());
  EXPECT_EQ(restored.ddpg().critic_target().parameters(),
            original->ddpg().critic_target().parameters());
  EXPECT_EQ(restored.ddpg().critic_optimizer().state().second_moment,
            original->ddpg().critic_optimizer().state().second_moment);
  EXPECT_EQ(restored.ddpg().observation_normalizer().mean(),
            original->ddpg().observation_normalizer().mean());
  EXPECT_EQ(restored.counters().updates, 100);
  EXPECT_EQ(restored.counters().policy_version, original->counters().policy_version);
  EXPECT_EQ(restored.replay_transitions(), original->replay_transitions());
  EXPECT_DOUBLE_EQ(restored.actor_learning_rate(), original->actor_learning_rate());
}

TEST(Checkpoint, WithoutReplayTheBufferStartsEmpty) {
  const std::filesystem::path dir(gw::testing::MakeTempDir("checkpoint_noreplay"));
  std::mt19937_64 rng(1);
  auto a = MakeLearner();
  Feed(a.get(), &rng, 8, 10);
  WriteCheckpointFile(CaptureCheckpoint(*a, {}, false), dir / "b.gwck");
  auto b = MakeLearner();
  RestoreCheckpoint(ReadCheckpointFile(dir / "b.gwck"), b.get());
  EXPECT_EQ(b->replay_transitions(), 0);
  EXPECT_EQ(b->ddpg().actor().parameters(), a->ddpg().actor().parameters());
}

class BadCheckpoint : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = std::filesystem::path(gw::testing::MakeTempDir("checkpoint_bad"));
    std::mt19937_64 rng(1);
    auto learner = MakeLearner();
    Feed(learner.get(), &rng, 8, 10);
    WriteCheckpointFile(CaptureCheckpoint(*learner, {}, true), dir_ / "good.gwck");
    std::ifstream in(dir_ / "good.gwck", std::ios::binary);
    bytes_.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  }
  std::string ErrorOf(const std::string& bytes) {
    std::ofstream(dir_ / "bad.gwck", std::ios::binary) << bytes;
    try {
      ReadCheckpointFile(dir_ / "bad.gwck");
    } catch (const CheckpointError& e) {
      return e.what();
    }
    return "";
  }
  std::filesystem::path dir_;
  std::string bytes_;
};

TEST_F(BadCheckpoint, TruncatedIsRefused) {
  EXPECT_NE(ErrorOf(bytes_.substr(0, bytes_.size() / 2)).find("truncated"), std::string::npos);
  EXPECT_NE(ErrorOf(bytes_.substr(0, 10)).find("GWCK"), std::string::npos);
}

TEST_F(BadCheckpoint, CorruptIsRefused) {
  std::string corrupt = bytes_;
  corrupt[corrupt.size() / 2] ^= 0x40;
  EXPECT_NE(ErrorOf(corrupt).find("CRC"), std::string::npos);
}

TEST_F(BadCheckpoint, ForeignFileIsRefused) {
  EXPECT_NE(ErrorOf("not a checkpoint at all, just some text").find("GWCK"), std::string::npos);
  EXPECT_THROW(ReadCheckpointFile(dir_ / "missing.gwck"), CheckpointError);
}

TEST_F(BadCheckpoint, OtherTaskDimensionsAreRefused) {
  Learner wider(Config(), {6, 2, 2, 2}, VectorF::Constant(2, -3), VectorF::Constant(2, 3));
  try {
    RestoreCheckpoint(ReadCheckpointFile(dir_ / "good.gwck"), &wider);
    FAIL() << "restored a checkpoint of other dimensions";
  } catch (const CheckpointError& e) {
    EXPECT_NE(std::string(e.what()).find("dimensions"), std::string::npos) << e.what();
  }
}

TEST(CheckpointFiles, ListedNewestFirstAndPruned) {
  const std::filesystem::path dir(gw::testing::MakeTempDir("checkpoint_files"));
  std::mt19937_64 rng(1);
  auto learner = MakeLearner();
  Feed(learner.get(), &rng, 6, 0);
  for (int64_t u : {5, 100, 20, 3000}) {
    WriteCheckpointFile(CaptureCheckpoint(*learner, {}, false), CheckpointPath(dir, u));
  }
  PruneCheckpoints(dir, 2);
  const auto left = ListCheckpoints(dir);
  ASSERT_EQ(left.size(), 2u);
  EXPECT_EQ(left[0], CheckpointPath(dir, 3000));
  EXPECT_EQ(left[1], CheckpointPath(dir, 100));
  // No temporary file is left behind by the atomic writes.
  int files = 0;
  for (const auto& e : std::filesystem::directory_iterator(dir / "checkpoints")) {
    (void)e;
    ++files;
  }
  EXPECT_EQ(files, 2);
}

TEST(RunProgress, ARoundOpenAtTheCheckpointIsRedoneAfterTheResume) {
  RunProgress p;
  p.training_episodes = 1600;
  p.evaluation_episodes = 300;
  p.training_env_steps = 400000;
  p.evaluation_env_steps = 60000;
  p.evaluation_rounds = 3;  // the third is open
  p.next_evaluation_at_episode = 2250;
  p.wall_offset_s = 10;
  p.best_success_rate = 0.6;
  const RunProgress closed = RunProgress::FromCheckpoint(p.ToCheckpoint(false, 123.5));
  EXPECT_EQ(closed.evaluation_rounds, 3);
  EXPECT_EQ(closed.next_evaluation_at_episode, 2250);
  EXPECT_EQ(closed.wall_offset_s, 123.5);
  EXPECT_EQ(closed.training_env_steps, 400000);
  EXPECT_EQ(closed.evaluation_env_steps, 60000);
  EXPECT_EQ(closed.best_success_rate, 0.6);
  EXPECT_LT(closed.first_success_90_wall_s, 0);
  const RunProgress open = RunProgress::FromCheckpoint(p.ToCheckpoint(true, 123.5));
  EXPECT_EQ(open.evaluation_rounds, 2);
  EXPECT_EQ(open.next_evaluation_at_episode, 1600);  // due at once
}

// The periodic checkpoint of the learner process: captured on the training thread, written on
// a background one while updates go on. The file must hold the state of the capture, not of
// the updates made during the write.
TEST(CheckpointFiles, ABackgroundCheckpointHoldsTheStateAtItsCaptureWhileTrainingGoesOn) {
  const std::filesystem::path dir(gw::testing::MakeTempDir("checkpoint_background"));
  RunDirectory run(dir, false, "# test\n");
  std::mt19937_64 rng(3);
  auto learner = MakeLearner();
  Feed(learner.get(), &rng, 12, 10);
  const int64_t captured_updates = learner->counters().updates;
  const std::string captured = CaptureCheckpoint(*learner, {}, true).SerializeAsString();
  run.BeginCheckpoint(*learner, {}, true, 3);
  Feed(learner.get(), &rng, 4, 10);  // training goes on during the write
  const std::optional<CheckpointWrite> written = run.FinishCheckpoint();
  ASSERT_TRUE(written.has_value() && written->ok());
  EXPECT_EQ(written->file, CheckpointPath(dir, captured_updates));
  EXPECT_EQ(ReadCheckpointFile(written->file).SerializeAsString(), captured);
  EXPECT_FALSE(run.FinishCheckpoint().has_value());  // nothing in flight any more
  // The next one, written in the foreground, is the newest.
  const std::filesystem::path next = run.WriteCheckpoint(*learner, {}, true, 3);
  EXPECT_EQ(ListCheckpoints(dir).front(), next);
  EXPECT_EQ(next, CheckpointPath(dir, learner->counters().updates));
}

TEST(CheckpointFiles, AFailedBackgroundWriteIsReportedAndTrainingGoesOn) {
  const std::filesystem::path dir(gw::testing::MakeTempDir("checkpoint_background_error"));
  RunDirectory run(dir, false, "# test\n");
  std::mt19937_64 rng(4);
  auto learner = MakeLearner();
  Feed(learner.get(), &rng, 6, 0);
  std::filesystem::remove_all(dir / "checkpoints");
  std::ofstream(dir / "checkpoints") << "a file where the folder should be";
  run.BeginCheckpoint(*learner, {}, false, 3);
  const std::optional<CheckpointWrite> failed = run.FinishCheckpoint();
  ASSERT_TRUE(failed.has_value());
  EXPECT_FALSE(failed->ok());
  EXPECT_EQ(run.failed_checkpoints(), 1);
  // The next one is tried again; a foreground (final) one that fails throws.
  EXPECT_THROW(run.WriteCheckpoint(*learner, {}, false, 3), CheckpointError);
  EXPECT_EQ(run.failed_checkpoints(), 2);
}

// Three checkpoints of one run, and the learner state each one holds (serialised), oldest first.
class NewestCheckpointDamaged : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = std::filesystem::path(gw::testing::MakeTempDir("checkpoint_damaged"));
    RunDirectory run(dir_, false, "# test\n");
    std::mt19937_64 rng(5);
    learner_ = MakeLearner();
    for (int i = 0; i < 3; ++i) {
      Feed(learner_.get(), &rng, 6, 5);
      files_.push_back(run.WriteCheckpoint(*learner_, {}, true, 5));
      held_.push_back(ReadCheckpointFile(files_.back()).SerializeAsString());
    }
  }
  void Damage(const std::filesystem::path& file, bool truncate) {
    std::string bytes = gw::testing::ReadFile(file.string());
    if (truncate) {
      bytes.resize(bytes.size() - 17);
    } else {
      bytes[bytes.size() - 40] ^= 0x08;  // one bit of the payload
    }
    std::ofstream(file, std::ios::binary | std::ios::trunc) << bytes;
  }
  std::filesystem::path dir_;
  std::unique_ptr<Learner> learner_;
  std::vector<std::filesystem::path> files_;
  std::vector<std::string> held_;
};

TEST_F(NewestCheckpointDamaged, ATruncatedNewestIsRefusedAndThePreviousOneIsUsed) {
  Damage(files_[2], /*truncate=*/true);
  RunDirectory resumed(dir_, true, "# test\n");
  const auto c = resumed.ReadNewestCheckpoint();
  ASSERT_TRUE(c.has_value());
  EXPECT_EQ(c->SerializeAsString(), held_[1]);
  // The refused file is kept beside the others for a look, and is no longer a checkpoint.
  EXPECT_TRUE(std::filesystem::exists(files_[2].string() + ".refused"));
  EXPECT_EQ(ListCheckpoints(dir_), (std::vector<std::filesystem::path>{files_[1], files_[0]}));
}

TEST_F(NewestCheckpointDamaged, ABitFlippedNewestIsRefusedAndThePreviousOneIsUsed) {
  Damage(files_[2], /*truncate=*/false);
  const NewestCheckpoint newest = ReadNewestGoodCheckpoint(dir_);
  EXPECT_EQ(newest.file, files_[1]);
  EXPECT_EQ(newest.checkpoint.SerializeAsString(), held_[1]);
  ASSERT_EQ(newest.refusals.size(), 1u);
  EXPECT_NE(newest.refusals[0].find("CRC"), std::string::npos) << newest.refusals[0];
  EXPECT_NE(newest.refusals[0].find(files_[2].filename().string()), std::string::npos);
}

// Resumed from the previous checkpoint, the run's next checkpoint has fewer updates than the
// refused one had: it must be the newest, and pruning must keep it.
TEST_F(NewestCheckpointDamaged, TheRunResumedFromThePreviousOneKeepsItsNewCheckpoints) {
  Damage(files_[2], /*truncate=*/true);
  RunDirectory resumed(dir_, true, "# test\n");
  auto learner = MakeLearner();
  RestoreCheckpoint(*resumed.ReadNewestCheckpoint(), learner.get());
  std::mt19937_64 rng(6);
  Feed(learner.get(), &rng, 1, 1);
  const std::filesystem::path next = resumed.WriteCheckpoint(*learner, {}, true, 1);
  EXPECT_EQ(ListCheckpoints(dir_), std::vector<std::filesystem::path>{next});
}

TEST_F(NewestCheckpointDamaged, WhenNoneReadsBackTheErrorNamesEachRefusal) {
  for (const auto& f : files_) Damage(f, /*truncate=*/true);
  try {
    ReadNewestGoodCheckpoint(dir_);
    FAIL() << "a run with only damaged checkpoints was resumed";
  } catch (const CheckpointError& e) {
    for (const auto& f : files_) {
      EXPECT_NE(std::string(e.what()).find(f.filename().string()), std::string::npos) << e.what();
    }
  }
  EXPECT_THROW(ReadNewestGoodCheckpoint(dir_), CheckpointError);  // none left: "holds no"
}

// A full disk: a tmpfs of 1 MiB in the test's own mount namespace, filled up by a filler file.
class FullDisk : public ::testing::Test {
 protected:
  void SetUp() override {
    std::string why;
    if (!gw::testing::SmallDisk::Available(&why)) GTEST_SKIP() << why;
    dir_ = std::filesystem::path(gw::testing::MakeTempDir("checkpoint_full_disk")) / "run";
    std::filesystem::create_directories(dir_);
    disk_ = std::make_unique<gw::testing::SmallDisk>(dir_.string(), 1 << 20);
  }
  void TearDown() override { disk_.reset(); }
  std::filesystem::path dir_;
  std::unique_ptr<gw::testing::SmallDisk> disk_;
};

TEST_F(FullDisk, ACheckpointThatDoesNotFitLeavesTheLastGoodOneAndTrainingGoesOn) {
  RunDirectory run(dir_, false, "# test\n");
  std::mt19937_64 rng(7);
  auto learner = MakeLearner();
  Feed(learner.get(), &rng, 6, 5);
  const std::filesystem::path good = run.WriteCheckpoint(*learner, {}, true, 3);
  const std::string good_bytes = gw::testing::ReadFile(good.string());
  run.RecordEpisode({1.0, false, 1, EpisodeOutcome::kSuccess, 10, "a", 1, 0});
  const std::string episodes_before = gw::testing::ReadFile((dir_ / "episodes.csv").string());

  const std::string filler = disk_->FillUp();
  ASSERT_EQ(disk_->free_bytes(), 0);
  Feed(learner.get(), &rng, 4, 5);  // training goes on
  run.BeginCheckpoint(*learner, {}, true, 3);
  const std::optional<CheckpointWrite> full = run.FinishCheckpoint();
  ASSERT_TRUE(full.has_value());
  EXPECT_FALSE(full->ok());
  EXPECT_NE(full->error.find("No space left on device"), std::string::npos) << full->error;
  try {
    run.WriteCheckpoint(*learner, {}, true, 3);  // the final one: an error naming the good one
    FAIL() << "a checkpoint was written to a full disk";
  } catch (const CheckpointError& e) {
    EXPECT_NE(std::string(e.what()).find(good.filename().string()), std::string::npos) << e.what();
  }
  // A row that does not fit is dropped whole: no half row for the next one to run into. (The
  // file's last page has room for short rows; this one is longer than a page.)
  run.RecordEpisode({2.0, false, 2, EpisodeOutcome::kTimeout, 10, std::string(5000, 'x'), 1, 0});
  EXPECT_EQ(gw::testing::ReadFile((dir_ / "episodes.csv").string()), episodes_before);
  // The last good checkpoint is intact and nothing half-written lies beside it.
  EXPECT_EQ(ListCheckpoints(dir_), std::vector<std::filesystem::path>{good});
  EXPECT_EQ(gw::testing::ReadFile(good.string()), good_bytes);
  int files = 0;
  for (const auto& e : std::filesystem::directory_iterator(dir_ / "checkpoints")) {
    (void)e;
    ++files;
  }
  EXPECT_EQ(files, 1);

  // With room again, checkpoints and rows are written again.
  std::filesystem::remove(filler);
  Feed(learner.get(), &rng, 1, 1);
  run.BeginCheckpoint(*learner, {}, true, 3);
  const std::optional<CheckpointWrite> again = run.FinishCheckpoint();
  ASSERT_TRUE(again.has_value());
  EXPECT_TRUE(again->ok()) << again->error;
  EXPECT_EQ(ListCheckpoints(dir_).front(), again->file);
  run.RecordEpisode({3.0, false, 3, EpisodeOutcome::kSuccess, 10, "a", 1, 0, 4, 17});
  EXPECT_EQ(gw::testing::ReadFile((dir_ / "episodes.csv").string()),
            episodes_before + "3.0,training,3,success,10,a,1,0,4,17\n");
}

}  // namespace
}  // namespace gw::learner
