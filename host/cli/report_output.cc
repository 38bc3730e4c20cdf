#include "host/cli/report_output.h"

#include <iostream>

#include <google/protobuf/descriptor.h>
#include <google/protobuf/struct.pb.h>
#include <google/protobuf/util/json_util.h>

#include "common/error.h"
#include "proto/report.pb.h"

namespace apprentice::cli {
namespace {

using google::protobuf::Descriptor;
using google::protobuf::FieldDescriptor;
using google::protobuf::Message;
using google::protobuf::Reflection;
using google::protobuf::Struct;
using google::protobuf::Value;

bool isWrapper(const Descriptor* d) {
  const std::string& n = d->full_name();
  return n == "google.protobuf.DoubleValue" || n == "google.protobuf.FloatValue" ||
         n == "google.protobuf.Int32Value" || n == "google.protobuf.UInt32Value" ||
         n == "google.protobuf.BoolValue" || n == "google.protobuf.StringValue";
}

// Types the mapping prints as plain JSON values: nothing inside them to reshape.
bool isJsonValue(const Descriptor* d) {
  return isWrapper(d) || d->file()->name() == "google/protobuf/struct.proto";
}

void reshape(const Message& m, Struct& obj);

// Applies the rules to one field's printed value (a message field, or one element of a
// repeated or map field).
void reshapeValue(const Message& m, Value& v) {
  if (!isJsonValue(m.GetDescriptor()) && v.has_struct_value()) reshape(m, *v.mutable_struct_value());
}

// The JSON of `m` as the mapping printed it is `obj`; adds the nulls and inlines the groups.
void reshape(const Message& m, Struct& obj) {
  const Descriptor* d = m.GetDescriptor();
  const Reflection* r = m.GetReflection();
  auto& fields = *obj.mutable_fields();
  for (int i = 0; i < d->field_count(); ++i) {
    const FieldDescriptor* f = d->field(i);
    if (f->cpp_type() != FieldDescriptor::CPPTYPE_MESSAGE) continue;
    const std::string& key = f->name();
    if (f->is_map()) {
      const FieldDescriptor* kf = f->message_type()->map_key();
      const FieldDescriptor* vf = f->message_type()->map_value();
      if (vf->cpp_type() != FieldDescriptor::CPPTYPE_MESSAGE || isJsonValue(vf->message_type())) continue;
      if (kf->cpp_type() != FieldDescriptor::CPPTYPE_STRING)
        throw Error("report " + d->full_name() + "." + key + ": only string map keys are supported");
      for (int k = 0; k < r->FieldSize(m, f); ++k) {
        const Message& entry = r->GetRepeatedMessage(m, f, k);
        const std::string name = entry.GetReflection()->GetString(entry, kf);
        reshapeValue(entry.GetReflection()->GetMessage(entry, vf),
                     (*fields[key].mutable_struct_value()->mutable_fields())[name]);
      }
    } else if (f->is_repeated()) {
      auto* list = fields[key].mutable_list_value();
      for (int k = 0; k < r->FieldSize(m, f) && k < list->values_size(); ++k)
        reshapeValue(r->GetRepeatedMessage(m, f, k), *list->mutable_values(k));
    } else if (!r->HasField(m, f)) {
      if (isWrapper(f->message_type())) fields[key].set_null_value(google::protobuf::NULL_VALUE);
    } else if (f->options().GetExtension(report::json_inline)) {
      Value group = fields[key];
      fields.erase(key);
      reshapeValue(r->GetMessage(m, f), group);
      for (const auto& [k, v] : group.struct_value().fields()) {
        if (fields.count(k)) throw Error("report " + d->full_name() + ": key '" + k + "' of " + key + " given twice");
        fields[k] = v;
      }
    } else {
      reshapeValue(r->GetMessage(m, f), fields[key]);
    }
  }
}

std::string print(const Message& m, bool pretty) {
  google::protobuf::util::JsonPrintOptions o;
  o.preserve_proto_field_names = true;
  o.always_print_primitive_fields = true;
  o.add_whitespace = pretty;
  std::string out;
  const auto st = google::protobuf::util::MessageToJsonString(m, &out, o);
  if (!st.ok()) throw Error("cannot print " + m.GetDescriptor()->full_name() + " as JSON: " + std::string(st.message()));
  return out;
}

void printLine(const std::string& s) {
  std::cout << s;
  if (!s.empty() && s.back() != '\n') std::cout << '\n';
  std::cout.flush();
}

}  // namespace

std::string reportJson(const Message& report) {
  Value doc;
  const auto st = google::protobuf::util::JsonStringToMessage(print(report, false), &doc);
  if (!st.ok()) throw Error("cannot read back the JSON of " + report.GetDescriptor()->full_name() + ": " +
                            std::string(st.message()));
  reshapeValue(report, doc);
  return print(doc, true);
}

void printReport(const Message& report, bool json, const std::string& text) {
  printLine(json ? reportJson(report) : text);
}

void printText(const std::string& text) { printLine(text); }

}  // namespace apprentice::cli
