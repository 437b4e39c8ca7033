#include "actor_worker/bench_node/live_policy.h"

#include <spdlog/spdlog.h>

#include "idl/config/task_fingerprint.h"
#include "learner/wire/policy_weights.h"

namespace gw::actor {

LivePolicy::LivePolicy(gw::dds::Participant* participant, uint64_t task_fingerprint,
                       const gw::learner::EpisodeDims& dims)
    : reader_(participant->MakeReader<gw::rl::v2::PolicyWeights>()),
      task_fingerprint_(task_fingerprint),
      dims_(dims) {}

bool LivePolicy::Poll() {
  bool newer = false;
  while (std::optional<gw::rl::v2::PolicyWeights> w = reader_.TakeNext()) {
    if (w->task_fingerprint() != task_fingerprint_) {
      ++refused_;
      if (!std::exchange(told_other_task_, true)) {
        spdlog::error(
            "policy weights version {} refused: the learner runs another task "
            "(fingerprint {}, the testbench's {})",
            w->version(), gw::config::TaskFingerprintText(w->task_fingerprint()),
            gw::config::TaskFingerprintText(task_fingerprint_));
      }
      continue;
    }
    gw::learner::PolicySnapshot snapshot;
    if (const std::string error = gw::learner::FromPolicyWeights(*w, &snapshot); !error.empty()) {
      ++refused_;
      spdlog::warn("policy weights version {} refused: {}", w->version(), error);
      continue;
    }
    if (snapshot.observation_dim() != dims_.observation ||
        snapshot.goal_dim() != dims_.goal_input ||
        snapshot.actor_shape.output_dim != dims_.action) {
      ++refused_;
      spdlog::warn("policy weights version {} refused: trained for another task's dimensions",
                   w->version());
      continue;
    }
    if (newest_ && snapshot.version <= newest_->version) continue;
    newest_ = std::make_shared<const gw::learner::PolicySnapshot>(std::move(snapshot));
    newer = true;
  }
  return newer;
}

bool LivePolicy::WaitForFirst(std::chrono::milliseconds timeout) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  while (!newest_) {
    Poll();
    if (newest_) break;
    const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(
        deadline - std::chrono::steady_clock::now());
    if (left.count() <= 0) return false;
    reader_.WaitForData(std::min(left, std::chrono::milliseconds(100)));
  }
  return true;
}

std::unique_ptr<ActionSource> LivePolicy::Newest() const {
  if (!newest_) return nullptr;
  return std::make_unique<PolicyActionSource>(
      *newest_, "live policy version " + std::to_string(newest_->version));
}

}  // namespace gw::actor
