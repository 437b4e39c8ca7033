#include "learner/node/ingest_gate_rule.h"

#include <algorithm>

namespace gw::learner {

size_t IngestGateRule::OpenAt(size_t live_actors) { return std::max(live_actors, kMinActors); }

bool IngestGateRule::Update(size_t waiting, size_t live_actors) {
  const bool was_open = open_;
  if (open_ && waiting >= CloseAt(live_actors)) open_ = false;
  if (!open_ && waiting <= OpenAt(live_actors)) open_ = true;
  return open_ != was_open;
}

}  // namespace gw::learner
