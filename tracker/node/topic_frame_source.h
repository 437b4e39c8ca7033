// FluoroFrame samples from the DDS domain as a FrameSource: the tracker process's default
// source.
//
// Next() waits for the next frame (the reader keeps only the newest: a frame that arrives
// while the previous one is being tracked replaces any older one waiting, so the tracker never
// falls behind the imaging) and returns it with its frame_seq as index and its acquisition
// stamp. It ends (empty) only when stop_requested() says so; it checks that every 100 ms.
// A payload that cannot be decoded (frame_check.h) or whose pixel pitch contradicts the
// registration is returned with `problem` set and no image, so the process can publish a
// TrackingPoints with tip_valid = false for exactly that frame.
#pragma once

#include <functional>
#include <memory>

#include "idl/config/tracker.pb.h"
#include "idl/dds/participant.h"
#include "tracker/io/frame_source.h"

namespace gw::tracker {

std::unique_ptr<FrameSource> OpenFrameTopic(gw::dds::Participant& participant,
                                            const gw::config::TrackerConfig& config,
                                            std::function<bool()> stop_requested);

}  // namespace gw::tracker
