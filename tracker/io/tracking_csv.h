// tracking.csv: one row per frame, as `gw-tracker track` writes it.
//
//   frame,tip_valid,confidence,tip_u_px,tip_v_px,tip_x_mm,tip_z_mm,x1_mm,z1_mm,...
//
// frame counts from 0; u to the right, v down, in pixels from the top-left corner (the centre
// of the top-left pixel is (0.5, 0.5)); x, z in image-plane mm relative to the insertion point
// (z up); points 1.. are the tracked points after the tip, point_spacing_mm apart. Cells of a
// frame without a valid tip are empty (never the last good values).
#pragma once

#include <cstdint>
#include <fstream>
#include <string>

#include "tracker/core/wire_tracker.h"

namespace gw::tracker {

class TrackingCsv {
 public:
  TrackingCsv(const std::string& path, int num_points);
  void Write(uint64_t frame, const TrackResult& result);
  void Close();  // throws if anything could not be written

 private:
  std::string path_;
  int num_points_;
  std::ofstream out_;
};

}  // namespace gw::tracker
