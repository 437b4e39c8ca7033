// LivePolicy: the testbench's `--policy live`: the newest PolicyWeights a running learner
// publishes on the domain, checked as an actor checks them (the task fingerprint, the CRC and
// layout, the dimensions), taken between episodes only, so an episode is run by one version.
#pragma once

#include <chrono>
#include <memory>
#include <optional>

#include "actor_worker/testbench/action_source.h"
#include "idl/dds/participant.h"
#include "learner/learning/episode.h"

namespace gw::actor {

class LivePolicy {
 public:
  LivePolicy(gw::dds::Participant* participant, uint64_t task_fingerprint,
             const gw::learner::EpisodeDims& dims);

  // Takes what arrived; true if a newer usable version is held now.
  bool Poll();
  // Waits up to `timeout` for the first usable weights.
  bool WaitForFirst(std::chrono::milliseconds timeout);
  // An action source of the newest usable version (nullptr before the first).
  std::unique_ptr<ActionSource> Newest() const;
  int64_t newest_version() const { return newest_ ? newest_->version : -1; }
  int64_t refused() const { return refused_; }

 private:
  gw::dds::Reader<gw::rl::v2::PolicyWeights> reader_;
  uint64_t task_fingerprint_;
  gw::learner::EpisodeDims dims_;
  std::shared_ptr<const gw::learner::PolicySnapshot> newest_;
  int64_t refused_ = 0;
  bool told_other_task_ = false;
};

}  // namespace gw::actor
