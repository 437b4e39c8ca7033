#include "idl/config/task_fingerprint.h"

#include <google/protobuf/io/coded_stream.h>
#include <google/protobuf/io/zero_copy_stream_impl_lite.h>
#include <google/protobuf/text_format.h>

#include <cstdio>
#include <vector>

namespace gw::config {
namespace {

namespace pb = google::protobuf;

std::string ValueText(const pb::Message& m, const pb::FieldDescriptor* f, int index) {
  std::string text;
  pb::TextFormat::PrintFieldValueToString(m, f, index, &text);
  return text;
}

// Appends "path: ours -> theirs" for every differing field of two messages of one type.
void Compare(const pb::Message& ours, const pb::Message& theirs, const std::string& prefix,
             std::vector<std::string>* out) {
  const pb::Descriptor* d = ours.GetDescriptor();
  const pb::Reflection* r = ours.GetReflection();
  for (int i = 0; i < d->field_count(); ++i) {
    const pb::FieldDescriptor* f = d->field(i);
    const std::string name = prefix + f->name();
    if (f->is_repeated()) {
      const int a = r->FieldSize(ours, f), b = r->FieldSize(theirs, f);
      std::string as, bs;
      for (int k = 0; k < a; ++k) as += (k ? ", " : "") + ValueText(ours, f, k);
      for (int k = 0; k < b; ++k) bs += (k ? ", " : "") + ValueText(theirs, f, k);
      if (as != bs) out->push_back(name + ": [" + as + "] -> [" + bs + "]");
      continue;
    }
    if (f->cpp_type() == pb::FieldDescriptor::CPPTYPE_MESSAGE) {
      Compare(r->GetMessage(ours, f), r->GetMessage(theirs, f), name + ".", out);
      continue;
    }
    const std::string a = ValueText(ours, f, -1), b = ValueText(theirs, f, -1);
    if (a != b) out->push_back(name + ": " + a + " -> " + b);
  }
}

}  // namespace

uint64_t TaskFingerprint(const TaskConfig& task) {
  std::string bytes;
  {
    pb::io::StringOutputStream stream(&bytes);
    pb::io::CodedOutputStream coded(&stream);
    coded.SetSerializationDeterministic(true);
    task.SerializeToCodedStream(&coded);
  }
  uint64_t hash = 14695981039346656037ull;  // FNV-1a 64 offset basis
  for (unsigned char c : bytes) {
    hash ^= c;
    hash *= 1099511628211ull;  // FNV prime
  }
  return hash;
}

std::string TaskFingerprintText(uint64_t fingerprint) {
  char text[17];
  std::snprintf(text, sizeof text, "%016llx", static_cast<unsigned long long>(fingerprint));
  return text;
}

std::string TaskDifferences(const TaskConfig& ours, const TaskConfig& theirs) {
  std::vector<std::string> lines;
  Compare(ours, theirs, "", &lines);
  std::string joined;
  for (const std::string& l : lines) joined += (joined.empty() ? "" : "; ") + l;
  return joined;
}

}  // namespace gw::config
