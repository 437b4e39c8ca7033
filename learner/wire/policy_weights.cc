#include "learner/wire/policy_weights.h"

#include <sstream>

#include "idl/dds/policy_weights_crc.h"

namespace gw::learner {
namespace {

constexpr char kLayoutPrefix[] = "gwnav-mlp-tanh:";

std::string LayoutId(const MlpShape& shape) {
  std::string id = kLayoutPrefix;
  const std::vector<int> widths = shape.Widths();
  for (size_t i = 0; i < widths.size(); ++i) id += (i ? "-" : "") + std::to_string(widths[i]);
  return id;
}

// Widths from a layout id; empty if it is not one of ours.
std::vector<int> ParseLayoutId(const std::string& id) {
  if (id.rfind(kLayoutPrefix, 0) != 0) return {};
  std::vector<int> widths;
  std::stringstream in(id.substr(sizeof kLayoutPrefix - 1));
  std::string part;
  while (std::getline(in, part, '-')) {
    try {
      size_t used = 0;
      const int w = std::stoi(part, &used);
      if (used != part.size() || w <= 0) return {};
      widths.push_back(w);
    } catch (const std::exception&) {
      return {};
    }
  }
  return widths.size() >= 2 ? widths : std::vector<int>{};
}

std::vector<gw::rl::v2::TensorLayout> Tensors(const MlpShape& shape) {
  std::vector<gw::rl::v2::TensorLayout> tensors;
  const std::vector<int> w = shape.Widths();
  uint32_t offset = 0;
  for (size_t l = 0; l + 1 < w.size(); ++l) {
    gw::rl::v2::TensorLayout weight, bias;
    weight.name("actor/" + std::to_string(l) + "/weight");
    weight.shape({static_cast<uint32_t>(w[l]), static_cast<uint32_t>(w[l + 1])});
    weight.offset(offset);
    offset += static_cast<uint32_t>(w[l] * w[l + 1]);
    bias.name("actor/" + std::to_string(l) + "/bias");
    bias.shape({static_cast<uint32_t>(w[l + 1])});
    bias.offset(offset);
    offset += static_cast<uint32_t>(w[l + 1]);
    tensors.push_back(weight);
    tensors.push_back(bias);
  }
  return tensors;
}

bool SameTensor(const gw::rl::v2::TensorLayout& a, const gw::rl::v2::TensorLayout& b) {
  return a.name() == b.name() && a.shape() == b.shape() && a.offset() == b.offset();
}

std::vector<float> ToVector(const VectorF& v) {
  return std::vector<float>(v.data(), v.data() + v.size());
}

VectorF FromVector(const std::vector<float>& v) {
  return Eigen::Map<const VectorF>(v.data(), static_cast<Eigen::Index>(v.size()));
}

gw::rl::v2::Normalizer ToNormalizer(const VectorF& mean, const VectorF& std, float clip) {
  gw::rl::v2::Normalizer n;
  n.mean(ToVector(mean));
  n.stddev(ToVector(std));
  n.clip(clip);
  return n;
}

}  // namespace

gw::rl::v2::PolicyWeights ToPolicyWeights(const PolicySnapshot& s) {
  gw::rl::v2::PolicyWeights w;
  w.version(static_cast<uint64_t>(s.version));
  w.learner_updates(static_cast<uint64_t>(s.learner_updates));
  w.layout_id(LayoutId(s.actor_shape));
  w.layout(Tensors(s.actor_shape));
  w.parameters(ToVector(s.actor_parameters));
  w.observation_normalizer(ToNormalizer(s.observation_mean, s.observation_std, s.clip));
  w.goal_normalizer(ToNormalizer(s.goal_mean, s.goal_std, s.clip));
  w.action_low(ToVector(s.action_low));
  w.action_high(ToVector(s.action_high));
  w.crc32(gw::dds::PolicyWeightsCrc(w));
  return w;
}

std::string FromPolicyWeights(const gw::rl::v2::PolicyWeights& w, PolicySnapshot* snapshot) {
  if (gw::dds::PolicyWeightsCrc(w) != w.crc32()) return "CRC-32 of the parameters does not match";
  const std::vector<int> widths = ParseLayoutId(w.layout_id());
  if (widths.empty()) return "unknown layout id '" + w.layout_id() + "'";
  PolicySnapshot s;
  s.actor_shape.input_dim = widths.front();
  s.actor_shape.hidden_units.assign(widths.begin() + 1, widths.end() - 1);
  s.actor_shape.output_dim = widths.back();
  s.actor_shape.output = OutputActivation::kTanh;
  const auto expected = Tensors(s.actor_shape);
  if (w.layout().size() != expected.size()) return "the tensor list does not match the layout id";
  for (size_t i = 0; i < expected.size(); ++i) {
    if (!SameTensor(w.layout()[i], expected[i])) {
      return "tensor '" + w.layout()[i].name() + "' does not match the layout id";
    }
  }
  const auto& on = w.observation_normalizer();
  const auto& gn = w.goal_normalizer();
  if (on.mean().size() != on.stddev().size() || gn.mean().size() != gn.stddev().size()) {
    return "normaliser mean and std differ in size";
  }
  if (on.clip() != gn.clip()) return "the two normalisers have different clips";
  s.version = static_cast<int64_t>(w.version());
  s.learner_updates = static_cast<int64_t>(w.learner_updates());
  s.actor_parameters = FromVector(w.parameters());
  s.observation_mean = FromVector(on.mean());
  s.observation_std = FromVector(on.stddev());
  s.goal_mean = FromVector(gn.mean());
  s.goal_std = FromVector(gn.stddev());
  s.clip = on.clip();
  s.action_low = FromVector(w.action_low());
  s.action_high = FromVector(w.action_high());
  if (std::string error = CheckSnapshot(s); !error.empty()) return error;
  *snapshot = std::move(s);
  return "";
}

}  // namespace gw::learner
