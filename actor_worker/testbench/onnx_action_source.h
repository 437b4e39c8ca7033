// OnnxActionSource: the exported actor (policy.onnx, learner/learning/onnx_export.h) run with
// OpenCV's dnn module, so a trained run can drive a bench without its learner and without our
// own network code: the file alone decides the actions.
//
// The model maps [raw observation | raw goal input] to physical actions; Act() maps them back
// to [-1, 1] with the task's action limits, the inverse of the scaling the export put in.
// The model's input width is found by a probe at load (OpenCV does not report it): a file whose
// width is not the task's is refused with both numbers.
#pragma once

#include <filesystem>
#include <memory>

#include "actor_worker/testbench/action_source.h"
#include "sim_core/control/action.h"

namespace gw::actor {

class OnnxActionSource : public ActionSource {
 public:
  // Throws std::runtime_error naming the file if OpenCV cannot load it or if it does not take
  // `input_dim` inputs and give `limits`' two actions.
  OnnxActionSource(const std::filesystem::path& path, int input_dim,
                   const gw::sim::ActionLimits& limits);
  ~OnnxActionSource() override;

  gw::learner::VectorF Act(const gw::learner::VectorF& observation,
                           const gw::learner::VectorF& goal_input) override;
  int64_t version() const override { return version_; }
  int input_dim() const override { return input_dim_; }
  std::string description() const override;

 private:
  struct Net;
  std::unique_ptr<Net> net_;
  std::filesystem::path path_;
  int input_dim_;
  gw::sim::ActionLimits limits_;
  int64_t version_ = -1;
};

}  // namespace gw::actor
