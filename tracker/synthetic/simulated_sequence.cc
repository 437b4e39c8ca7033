#include "tracker/synthetic/simulated_sequence.h"

#include <random>
#include <stdexcept>

#include "sim_core/physics/simulator.h"

namespace gw::tracker {

std::string ManoeuvreName(Manoeuvre manoeuvre) {
  switch (manoeuvre) {
    case Manoeuvre::kRandom:
      return "random";
    case Manoeuvre::kWiggle:
      return "wiggle";
    case Manoeuvre::kStraightPush:
      return "push";
  }
  return "?";
}

SimulatedEpisode SimulateEpisode(const gw::config::SimConfig& sim_config,
                                 const gw::sim::VesselTree& vessel, double control_period_s,
                                 const gw::sim::ActionLimits& limits, Manoeuvre manoeuvre,
                                 int steps, uint64_t seed) {
  gw::sim::Simulator sim(sim_config, vessel, control_period_s, limits);
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  SimulatedEpisode episode;
  episode.wire_radius_mm = sim.wire().outer_radius_mm;
  for (int k = 0; k < steps; ++k) {
    gw::sim::Action action;
    switch (manoeuvre) {
      case Manoeuvre::kRandom:  // as gw-sim's random policy: mostly forward
        action = {(2 * unit(rng) - 1) * limits.max_rotation_rad_s,
                  (1.5 * unit(rng) - 0.5) * limits.max_translation_mm_s};
        break;
      case Manoeuvre::kWiggle:  // rotate back and forth while pushing
        action = {(k / 4) % 2 ? limits.max_rotation_rad_s : -limits.max_rotation_rad_s,
                  0.5 * limits.max_translation_mm_s};
        break;
      case Manoeuvre::kStraightPush:
        action = {0.0, 0.6 * limits.max_translation_mm_s};
        break;
    }
    const gw::sim::StepOutput& out = sim.Step(action);
    episode.shapes_mm.push_back(out.shape_mm);
    episode.truth_mm.push_back(out.tracking_image_mm);
    episode.tip_px.push_back(sim.carm().ToPixel(out.tip_mm));
    episode.tip_world_mm.push_back(out.tip_mm);
    episode.tip_branch.push_back(out.tip_branch);
  }
  return episode;
}

cv::Mat RenderStep(const SimulatedEpisode& episode, const gw::sim::FluoroscopyRenderer& renderer,
                   size_t step) {
  cv::Mat frame;
  renderer.Render(episode.shapes_mm.at(step), episode.wire_radius_mm, step, &frame);
  return frame;
}

gw::config::TrackerConfig TrackerConfigFor(const gw::sim::CArm& carm,
                                           const gw::sim::VesselTree& vessel,
                                           double wire_diameter_mm,
                                           gw::config::TrackerConfig base) {
  const auto& g = carm.geometry();
  base.set_pixel_pitch_mm(g.pixel_pitch_mm);
  base.set_magnification(carm.magnification());
  const Eigen::Vector2d insertion = carm.ToPixel(vessel.insertion().point_mm);
  base.set_insertion_u_px(insertion.x());
  base.set_insertion_v_px(insertion.y());
  base.set_wire_diameter_mm(wire_diameter_mm);
  auto* imaging = base.mutable_imaging();
  imaging->set_source_to_image_mm(g.source_to_image_mm);
  imaging->set_source_to_isocenter_mm(g.source_to_isocenter_mm);
  imaging->set_pixel_pitch_mm(g.pixel_pitch_mm);
  imaging->set_width_px(g.width_px);
  imaging->set_height_px(g.height_px);
  imaging->set_lao_deg(g.lao_deg);
  return base;
}

}  // namespace gw::tracker
