// Ground truth for the tracker: simulated episodes, rendered as synthetic fluoroscopy.
//
// The simulator moves the wire; sim_core's renderer draws each control step as a frame; the
// truth is what the simulator reports as the task's observation (StepOutput::tracking_image_mm:
// the wire inside the body, tip first, in image-plane mm relative to the insertion point) and
// the tip's pixel. One episode is simulated once and rendered under as many imaging conditions
// as wanted (photon count, contrast), so conditions differ only in the image.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "idl/config/sim.pb.h"
#include "idl/config/tracker.pb.h"
#include "sim_core/anatomy/vessel_tree.h"
#include "sim_core/control/action.h"
#include "sim_core/imaging/carm.h"
#include "sim_core/imaging/fluoroscopy.h"

namespace gw::tracker {

enum class Manoeuvre { kRandom, kWiggle, kStraightPush };
std::string ManoeuvreName(Manoeuvre manoeuvre);

struct SimulatedEpisode {
  std::vector<std::vector<Eigen::Vector3d>> shapes_mm;  // the whole wire per step (world)
  std::vector<std::vector<Eigen::Vector2d>> truth_mm;   // tracking_image_mm per step
  std::vector<Eigen::Vector2d> tip_px;                  // the tip's pixel per step
  std::vector<Eigen::Vector3d> tip_world_mm;            // the tip per step (world)
  std::vector<int> tip_branch;                          // the branch holding it per step
  double wire_radius_mm = 0;
};

// Simulates `steps` control steps of a manoeuvre from the initial state.
SimulatedEpisode SimulateEpisode(const gw::config::SimConfig& sim_config,
                                 const gw::sim::VesselTree& vessel, double control_period_s,
                                 const gw::sim::ActionLimits& limits, Manoeuvre manoeuvre,
                                 int steps, uint64_t seed);

// Frame k of the episode under `renderer` (CV_8UC1).
cv::Mat RenderStep(const SimulatedEpisode& episode, const gw::sim::FluoroscopyRenderer& renderer,
                   size_t step);

// `base` with the geometry of this C-arm, vessel and wire filled in: pixel pitch,
// magnification, the insertion's pixel, the wire's diameter, the imaging block.
gw::config::TrackerConfig TrackerConfigFor(const gw::sim::CArm& carm,
                                           const gw::sim::VesselTree& vessel,
                                           double wire_diameter_mm, gw::config::TrackerConfig base);

}  // namespace gw::tracker
