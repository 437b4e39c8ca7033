#include "tracker/core/tip_filter.h"

#include <Eigen/Dense>

namespace gw::tracker {

TipFilter::TipFilter(const gw::config::TipFilterConfig& config)
    : process_variance_(config.process_noise_mm() * config.process_noise_mm()),
      measurement_variance_(config.measurement_noise_mm() * config.measurement_noise_mm()),
      gate_mm_(config.gate_mm()),
      reacquire_after_frames_(config.reacquire_after_frames()) {}

std::optional<Eigen::Vector2d> TipFilter::Predict() {
  if (!tracking_) {
    prediction_.reset();
    return prediction_;
  }
  Eigen::Matrix4d f = Eigen::Matrix4d::Identity();
  f(0, 2) = f(1, 3) = 1.0;  // one frame
  // Process noise enters as a random velocity change (white acceleration, discretised).
  Eigen::Matrix4d q = Eigen::Matrix4d::Zero();
  q(0, 0) = q(1, 1) = 0.25 * process_variance_;
  q(0, 2) = q(2, 0) = q(1, 3) = q(3, 1) = 0.5 * process_variance_;
  q(2, 2) = q(3, 3) = process_variance_;
  x_ = f * x_;
  p_ = f * p_ * f.transpose() + q;
  prediction_ = x_.head<2>();
  return prediction_;
}

bool TipFilter::Accepts(const Eigen::Vector2d& tip_mm) const {
  return !prediction_ || (tip_mm - *prediction_).norm() <= gate_mm_;
}

void TipFilter::Update(const Eigen::Vector2d& tip_mm) {
  misses_ = 0;
  if (!tracking_) {
    tracking_ = true;
    x_ << tip_mm, 0, 0;
    p_ = Eigen::Matrix4d::Identity() * measurement_variance_;
    p_(2, 2) = p_(3, 3) = gate_mm_ * gate_mm_;  // velocity unknown: up to a gate per frame
    return;
  }
  Eigen::Matrix<double, 2, 4> h = Eigen::Matrix<double, 2, 4>::Zero();
  h(0, 0) = h(1, 1) = 1.0;
  const Eigen::Matrix2d s =
      h * p_ * h.transpose() + Eigen::Matrix2d::Identity() * measurement_variance_;
  const Eigen::Matrix<double, 4, 2> k = p_ * h.transpose() * s.inverse();
  x_ += k * (tip_mm - h * x_);
  p_ = (Eigen::Matrix4d::Identity() - k * h) * p_;
}

void TipFilter::Miss() {
  // A frame without a tip is published with tip_valid = false, and the testbench stops the wire
  // on it: the tip is next expected where it was last seen, not where its old velocity would
  // have carried it over the frames it was not seen in.
  x_.tail<2>().setZero();
  if (tracking_ && ++misses_ >= reacquire_after_frames_) {
    tracking_ = false;
    misses_ = 0;
  }
}

}  // namespace gw::tracker
