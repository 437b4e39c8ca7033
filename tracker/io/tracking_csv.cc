#include "tracker/io/tracking_csv.h"

#include <iomanip>
#include <stdexcept>

namespace gw::tracker {

TrackingCsv::TrackingCsv(const std::string& path, int num_points)
    : path_(path), num_points_(num_points), out_(path) {
  if (!out_) throw std::runtime_error(path + ": cannot write");
  out_ << "frame,tip_valid,confidence,tip_u_px,tip_v_px,tip_x_mm,tip_z_mm";
  for (int k = 1; k < num_points_; ++k) out_ << ",x" << k << "_mm,z" << k << "_mm";
  out_ << '\n' << std::fixed << std::setprecision(3);
}

void TrackingCsv::Write(uint64_t frame, const TrackResult& result) {
  out_ << frame << ',' << (result.tip_valid ? 1 : 0) << ',' << result.confidence;
  if (result.tip_valid) {
    out_ << ',' << result.tip_px.x() << ',' << result.tip_px.y() << ',' << result.tip_mm.x() << ','
         << result.tip_mm.y();
  } else {
    out_ << ",,,,";
  }
  for (int k = 1; k < num_points_; ++k) {
    if (result.tip_valid && k < static_cast<int>(result.points_mm.size())) {
      out_ << ',' << result.points_mm[static_cast<size_t>(k)].x() << ','
           << result.points_mm[static_cast<size_t>(k)].y();
    } else {
      out_ << ",,";
    }
  }
  out_ << '\n';
}

void TrackingCsv::Close() {
  out_.close();
  if (!out_) throw std::runtime_error(path_ + ": write failed");
}

}  // namespace gw::tracker
