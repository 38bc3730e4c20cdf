#include "host/common/json_out.h"

#include <google/protobuf/util/json_util.h>

#include "common/error.h"

namespace apprentice::json {

Value null() {
  Value v;
  v.set_null_value(google::protobuf::NULL_VALUE);
  return v;
}
Value number(double x) {
  Value v;
  v.set_number_value(x);
  return v;
}
Value boolean(bool b) {
  Value v;
  v.set_bool_value(b);
  return v;
}
Value string(const std::string& s) {
  Value v;
  v.set_string_value(s);
  return v;
}
Value array(const std::vector<Value>& items) {
  Value v;
  auto* l = v.mutable_list_value();
  for (const auto& i : items) *l->add_values() = i;
  return v;
}
Value numbers(const std::vector<double>& xs) {
  Value v;
  auto* l = v.mutable_list_value();
  for (double x : xs) l->add_values()->set_number_value(x);
  return v;
}
Value object(const Object& o) {
  Value v;
  *v.mutable_struct_value() = o;
  return v;
}
void set(Object& o, const std::string& key, const Value& v) { (*o.mutable_fields())[key] = v; }

std::string print(const Object& o, bool pretty) {
  google::protobuf::util::JsonPrintOptions opt;
  opt.add_whitespace = pretty;
  std::string out;
  auto st = google::protobuf::util::MessageToJsonString(o, &out, opt);
  if (!st.ok()) throw Error("cannot print JSON: " + std::string(st.message()));
  return out;
}

}  // namespace apprentice::json
