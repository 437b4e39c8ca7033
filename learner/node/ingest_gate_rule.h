// IngestGateRule: when the learner tells its actors to stop starting training episodes
// (gw/rl/IngestGate; idl/wire/gw_rl.idl says why the flow control is in the application).
//
// The learner holds the finished episodes its rate limiter has not let in yet ("waiting"). The
// gate closes when they reach close_at = 2 m, m = max(live actors, kMinActors): enough work for
// the learner while each actor finishes the episode it is in (up to one more per actor), and a
// backlog of 2 m episodes is still a few seconds of data, fresher than what the DDS queues held
// before. It opens again at open_at = m, so that it changes state every few episodes and not
// once per episode, while the learner still has m episodes to train on as the actors start
// theirs. Taking chunks from DDS stops only at take_limit = 4 m (actors that ignore the gate:
// an older build); then the chunk reader's history fills and DDS holds the writers back.
#pragma once

#include <cstddef>

namespace gw::learner {

class IngestGateRule {
 public:
  // Below this many live actors the thresholds stay at their values for this many.
  static constexpr size_t kMinActors = 8;

  // Updates the gate for `waiting` episodes held and `live_actors` actors; true when it opened
  // or closed.
  bool Update(size_t waiting, size_t live_actors);
  bool open() const { return open_; }

  static size_t OpenAt(size_t live_actors);
  static size_t CloseAt(size_t live_actors) { return 2 * OpenAt(live_actors); }
  static size_t TakeLimit(size_t live_actors) { return 4 * OpenAt(live_actors); }

 private:
  bool open_ = true;
};

}  // namespace gw::learner
