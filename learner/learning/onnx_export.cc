#include "learner/learning/onnx_export.h"

#include <stdexcept>

#include "deploy/runtime/atomic_file.h"
#include "learner/learning/onnx_model.pb.h"

namespace gw::learner {
namespace {

using RowMajorF = Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

void AddTensor(onnx::GraphProto* graph, const std::string& name, const RowMajorF& m,
               bool as_vector) {
  onnx::TensorProto* t = graph->add_initializer();
  t->set_name(name);
  t->set_data_type(onnx::TensorProto::FLOAT);
  if (as_vector) {
    t->add_dims(m.size());
  } else {
    t->add_dims(m.rows());
    t->add_dims(m.cols());
  }
  t->set_raw_data(std::string(reinterpret_cast<const char*>(m.data()), m.size() * sizeof(float)));
}

onnx::NodeProto* AddNode(onnx::GraphProto* graph, const std::string& op,
                         std::initializer_list<std::string> inputs, const std::string& output) {
  onnx::NodeProto* n = graph->add_node();
  n->set_op_type(op);
  n->set_name(output);
  for (const std::string& in : inputs) n->add_input(in);
  n->add_output(output);
  return n;
}

void AddIntAttribute(onnx::NodeProto* node, const std::string& name, int64_t value) {
  onnx::AttributeProto* a = node->add_attribute();
  a->set_name(name);
  a->set_type(onnx::AttributeProto::INT);
  a->set_i(value);
}

void AddFloatAttribute(onnx::NodeProto* node, const std::string& name, float value) {
  onnx::AttributeProto* a = node->add_attribute();
  a->set_name(name);
  a->set_type(onnx::AttributeProto::FLOAT);
  a->set_f(value);
}

void AddValueInfo(google::protobuf::RepeatedPtrField<onnx::ValueInfoProto>* list,
                  const std::string& name, int64_t width) {
  onnx::ValueInfoProto* v = list->Add();
  v->set_name(name);
  auto* tensor = v->mutable_type()->mutable_tensor_type();
  tensor->set_elem_type(onnx::TensorProto::FLOAT);
  tensor->mutable_shape()->add_dim()->set_dim_param("batch");
  tensor->mutable_shape()->add_dim()->set_dim_value(width);
}

// A Gemm computing y = x B^T + c with B given as (out x in).
std::string AddDense(onnx::GraphProto* graph, const std::string& name, const std::string& input,
                     const RowMajorF& weight_out_in, const RowMajorF& bias) {
  AddTensor(graph, name + ".weight", weight_out_in, false);
  AddTensor(graph, name + ".bias", bias, true);
  onnx::NodeProto* n = AddNode(graph, "Gemm", {input, name + ".weight", name + ".bias"}, name);
  AddIntAttribute(n, "transB", 1);
  return name;
}

}  // namespace

std::string PolicyToOnnx(const PolicySnapshot& s, const std::string& doc) {
  const std::string error = CheckSnapshot(s);
  if (!error.empty()) throw std::invalid_argument("ONNX export: " + error);
  std::mt19937_64 unused(0);
  Mlp actor(s.actor_shape, &unused);
  actor.parameters() = s.actor_parameters;

  onnx::ModelProto model;
  model.set_ir_version(7);
  model.set_producer_name("gwnav");
  model.set_producer_version("1");
  model.set_model_version(s.version);
  model.set_doc_string(doc);
  onnx::OperatorSetIdProto* opset = model.add_opset_import();
  opset->set_domain("");
  opset->set_version(9);
  onnx::GraphProto* graph = model.mutable_graph();
  graph->set_name("gwnav_actor");

  const int o = s.observation_dim(), g = s.goal_dim(), in = o + g;
  AddValueInfo(graph->mutable_input(), "observation_goal", in);

  // Normalisation as a diagonal Gemm, the exact float factors Policy uses.
  VectorF inv_std(in), mean(in);
  inv_std << s.observation_std.cwiseInverse(), s.goal_std.cwiseInverse();
  mean << s.observation_mean, s.goal_mean;
  RowMajorF diag = RowMajorF::Zero(in, in);
  diag.diagonal() = inv_std;
  RowMajorF shift = (-mean.cwiseProduct(inv_std)).transpose();
  std::string x = AddDense(graph, "normalize", "observation_goal", diag, shift);
  onnx::NodeProto* clip = AddNode(graph, "Clip", {x}, "normalize_clip");
  AddFloatAttribute(clip, "min", -s.clip);
  AddFloatAttribute(clip, "max", s.clip);
  x = "normalize_clip";

  for (int l = 0; l < actor.layer_count(); ++l) {
    const RowMajorF w = actor.weight(l);
    const RowMajorF b = actor.bias(l).transpose();
    x = AddDense(graph, "layer" + std::to_string(l), x, w, b);
    const bool last = l + 1 == actor.layer_count();
    const std::string act = x + (last ? "_tanh" : "_relu");
    AddNode(graph, last ? "Tanh" : "Relu", {x}, act);
    x = act;
  }

  const int a = s.actor_shape.output_dim;
  RowMajorF scale = RowMajorF::Zero(a, a);
  scale.diagonal() = (s.action_high - s.action_low) * 0.5f;
  const RowMajorF offset = ((s.action_high + s.action_low) * 0.5f).transpose();
  const std::string out = AddDense(graph, "to_physical", x, scale, offset);
  // Rename the last node's output to the graph output.
  graph->mutable_node(graph->node_size() - 1)->set_output(0, "action");
  (void)out;
  AddValueInfo(graph->mutable_output(), "action", a);
  std::string bytes;
  if (!model.SerializeToString(&bytes))
    throw std::runtime_error("ONNX export: serialisation failed");
  return bytes;
}

void ExportPolicyOnnx(const PolicySnapshot& snapshot, const std::filesystem::path& path,
                      const std::string& doc) {
  gw::deploy::WriteFileAtomically(path, PolicyToOnnx(snapshot, doc));
}

}  // namespace gw::learner
