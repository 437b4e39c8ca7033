// C-arm projection: a point source and a flat detector, the patient between them.
//
// The source sits on the -y side at source_to_isocenter_mm from the isocentre, the detector on
// the +y side, source_to_image_mm from the source (about 1200 mm). Magnification at the
// isocentre = source_to_image / source_to_isocenter (about 1.5). The view can be rotated
// about the patient's long axis (z) by lao_deg. Detector coordinates are (u, v) in mm with u
// along the rotated x and v along z; ToIsocenterMm divides by the magnification, giving the
// image-plane (x, z) coordinates in patient millimetres the navigation task observes.
#pragma once

#include <Eigen/Core>

#include "idl/config/sim.pb.h"
#include "sim_core/anatomy/vessel_tree.h"

namespace gw::sim {

struct CArmGeometry {
  double source_to_image_mm = 1200.0;
  double source_to_isocenter_mm = 800.0;  // magnification 1.5
  double lao_deg = 0.0;                   // 0 = anterior-posterior view
  Eigen::Vector3d isocenter_mm = Eigen::Vector3d::Zero();
  double pixel_pitch_mm = 0.3;  // detector pixel
  int width_px = 512, height_px = 512;
};

class CArm {
 public:
  explicit CArm(const CArmGeometry& geometry);
  const CArmGeometry& geometry() const { return g_; }
  double magnification() const { return g_.source_to_image_mm / g_.source_to_isocenter_mm; }
  // Detector coordinates (mm) of a world point; perspective.
  Eigen::Vector2d ProjectToDetector(const Eigen::Vector3d& p_world_mm) const;
  // Image-plane coordinates at the isocentre scale (mm): detector / magnification.
  Eigen::Vector2d ToIsocenterMm(const Eigen::Vector3d& p_world_mm) const;
  // Pixel coordinates (u = column, v = row) with v growing downwards (cranial end up),
  // measured from the top-left corner of the image: the centre of the top-left pixel is
  // (0.5, 0.5) and the detector's centre is (width / 2, height / 2).
  Eigen::Vector2d ToPixel(const Eigen::Vector3d& p_world_mm) const;
  // The X-ray source (world mm), and the point of the detector plane (world mm) that the pixel
  // `px` images: every point of the line between them projects onto `px` (back-projection).
  Eigen::Vector3d SourceMm() const;
  Eigen::Vector3d DetectorPointMm(const Eigen::Vector2d& px) const;
  // Local magnification at depth of a point (for drawing radii).
  double MagnificationAt(const Eigen::Vector3d& p_world_mm) const;
  // Depth of a point along the viewing axis, from the isocentre (mm, > 0 towards the detector).
  double DepthMm(const Eigen::Vector3d& p_world_mm) const;

 private:
  CArmGeometry g_;
  Eigen::Vector3d u_axis_, depth_axis_;
};

// The C-arm geometry of an imaging config, its isocentre at the centre of the bounding box of
// what the wire can reach (VesselTree::ReachableBounds: the tree without the vein behind the
// insertion point), so the field of view is spent on the task.
CArmGeometry CArmFromConfig(const gw::config::ImagingConfig& imaging, const VesselTree& vessel);

}  // namespace gw::sim
