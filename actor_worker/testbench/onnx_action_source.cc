#include "actor_worker/testbench/onnx_action_source.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <opencv2/dnn.hpp>
#include <regex>
#include <sstream>

#include "learner/learning/onnx_model.pb.h"

namespace gw::actor {

struct OnnxActionSource::Net {
  cv::dnn::Net net;
  cv::Mat input;
};

namespace {

// The policy version the export wrote into the model's doc string ("... policy version N"),
// or -1.
int64_t VersionOf(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  onnx::ModelProto model;
  if (!in || !model.ParseFromIstream(&in)) return -1;
  std::smatch match;
  const std::string doc = model.doc_string();
  if (std::regex_search(doc, match, std::regex("policy version ([0-9]+)")))
    return std::stoll(match[1].str());
  return -1;
}

}  // namespace

OnnxActionSource::OnnxActionSource(const std::filesystem::path& path, int input_dim,
                                   const gw::sim::ActionLimits& limits)
    : net_(std::make_unique<Net>()), path_(path), input_dim_(input_dim), limits_(limits) {
  if (!std::filesystem::is_regular_file(path))
    throw std::runtime_error(path.string() + ": no such file");
  try {
    net_->net = cv::dnn::readNetFromONNX(path.string());
  } catch (const cv::Exception& e) {
    throw std::runtime_error(path.string() + ": OpenCV cannot load it as ONNX: " + e.what());
  }
  if (net_->net.empty()) throw std::runtime_error(path.string() + ": OpenCV loaded no network");
  net_->net.setPreferableBackend(cv::dnn::DNN_BACKEND_OPENCV);
  net_->net.setPreferableTarget(cv::dnn::DNN_TARGET_CPU);
  net_->input = cv::Mat::zeros(1, input_dim, CV_32F);
  // The probe: a model of another width fails in its first Gemm.
  cv::Mat out;
  try {
    net_->net.setInput(net_->input);
    out = net_->net.forward();
  } catch (const cv::Exception& e) {
    throw std::runtime_error(path.string() + ": does not take " + std::to_string(input_dim) +
                             " inputs (observation + goal input of this task): " + e.what());
  }
  if (out.total() != 2)
    throw std::runtime_error(path.string() + ": gives " + std::to_string(out.total()) +
                             " actions, the task has 2");
  version_ = VersionOf(path);
}

OnnxActionSource::~OnnxActionSource() = default;

gw::learner::VectorF OnnxActionSource::Act(const gw::learner::VectorF& observation,
                                           const gw::learner::VectorF& goal_input) {
  if (observation.size() + goal_input.size() != input_dim_)
    throw std::invalid_argument("OnnxActionSource: input of width " +
                                std::to_string(observation.size() + goal_input.size()) +
                                ", the model takes " + std::to_string(input_dim_));
  float* in = net_->input.ptr<float>(0);
  std::copy(observation.data(), observation.data() + observation.size(), in);
  std::copy(goal_input.data(), goal_input.data() + goal_input.size(), in + observation.size());
  net_->net.setInput(net_->input);
  const cv::Mat out = net_->net.forward();
  // Physical (rotation rad/s, translation mm/s), symmetric limits -> [-1, 1].
  gw::learner::VectorF action(2);
  action[0] = static_cast<float>(out.at<float>(0, 0) / limits_.max_rotation_rad_s);
  action[1] = static_cast<float>(out.at<float>(0, 1) / limits_.max_translation_mm_s);
  for (int k = 0; k < 2; ++k) {
    if (!std::isfinite(action[k])) action[k] = 0;
    action[k] = std::clamp(action[k], -1.0f, 1.0f);
  }
  return action;
}

std::string OnnxActionSource::description() const {
  std::ostringstream text;
  text << path_.string() << " (OpenCV dnn";
  if (version_ >= 0) text << ", policy version " << version_;
  text << ")";
  return text.str();
}

}  // namespace gw::actor
