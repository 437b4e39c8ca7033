// The tracker's pipeline: one fluoroscopy frame in, the wire's points out.
//
//   frame -> attenuation A = -log I -> ridge strength (ridge_filter.h), in a window around the
//   last track -> hysteresis (seeds above high_threshold grown through low_threshold) -> the
//   connected ridge that passes the insertion point -> thinning (Zhang-Suen,
//   cv::ximgproc::thinning, over that ridge's bounding box only) -> skeleton graph from the
//   insertion (skeleton_graph.h) -> the tip: the farthest end within the gate of the Kalman
//   prediction (or, without a track, the farthest end) -> centreline refined to sub-pixel across
//   the ridge, smoothed, tip refined along the wire (where the profile falls to half way between
//   the wire and the local background, one wire radius back: the rounded end's centre) -> resampled
//   every point_spacing_mm from the tip.
//
// Why these: the literature on guidewire tracking in fluoroscopy (Baert et al. 2003, Heibel
// et al. 2010, Vandini et al. 2017) builds on Hessian ridge measures at the wire's scale, with
// connectivity to the known entry point and temporal prediction to reject vessel edges and
// crossings; learned trackers do better on real data, but need training data this project does
// not yet have, and the classical pipeline is transparent and fast on one core.
//
// A frame whose search window is ridge in more than max_seed_fraction of its pixels is noise or
// texture (a path through it always reaches the insertion point) and has no wire.
// A frame's tip is valid only if a wire was found, its tip is inside the image (not within
// one wire diameter of the border), it passed the gate, and the confidence (the ridge strength
// near the tip between the two thresholds, lowered by the distance to the prediction) reaches
// min_confidence. An invalid frame has no points: nothing stale is reported.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <opencv2/core.hpp>
#include <optional>
#include <string>
#include <vector>

#include "idl/config/tracker.pb.h"
#include "tracker/core/image_plane.h"
#include "tracker/core/ridge_filter.h"
#include "tracker/core/scratch_image.h"
#include "tracker/core/tip_filter.h"

namespace gw::tracker {

struct TrackResult {
  uint64_t frame_index = 0;  // frames tracked so far, this one included
  bool wire_found = false;   // a ridge passes the insertion point
  bool tip_valid = false;
  double confidence = 0;  // 0..1
  std::string reason;     // why tip_valid is false; empty when it is true
  Eigen::Vector2d tip_px = Eigen::Vector2d::Zero();
  Eigen::Vector2d tip_mm = Eigen::Vector2d::Zero();
  // num_points at most, point_spacing_mm apart from the tip (never past the insertion);
  // empty unless tip_valid.
  std::vector<Eigen::Vector2d> points_mm;
  // The whole smoothed wire, tip first, ending at the insertion point; kept when the tip is
  // invalid but a wire was found (for the overlay).
  std::vector<Eigen::Vector2d> wire_px;
  cv::Rect window;  // where this frame was searched
};

class WireTracker {
 public:
  explicit WireTracker(const gw::config::TrackerConfig& config);

  // frame: CV_8UC1 or CV_16UC1, oriented (image_plane.h), checked (frame_check.h).
  const TrackResult& Track(const cv::Mat& frame);
  // Forgets the track (a new sequence).
  void Reset();

  const ImagePlane& plane() const { return plane_; }
  const TrackResult& last() const { return result_; }

 private:
  // The whole frame, or with a track the region around the previous frame's wire.
  cv::Rect SearchWindow(const cv::Size& size) const;
  // Fills wire_found, wire_px, tip_px and confidence; false (with the reason) if no wire.
  bool FindWire(const cv::Mat& frame, const cv::Rect& window,
                const std::optional<Eigen::Vector2d>& prediction);
  void Fail(std::string reason);

  gw::config::TrackerConfig config_;
  ImagePlane plane_;
  RidgeFilter ridge_;
  TipFilter tip_filter_;
  double wire_radius_px_;
  double search_margin_px_ = 0;
  TrackResult result_;  // also the previous frame's, which the next search window follows
  // Scratch, reused frame to frame: views of the search window's size (scratch_image.h).
  ScratchImage attenuation_, strength_, low_, high_, labels_, mask_;
  cv::Mat stats_, centroids_, skeleton_, smooth_;  // skeleton_: of the wire's box only
};

}  // namespace gw::tracker
