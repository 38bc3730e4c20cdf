#include "host/common/report_values.h"

namespace apprentice::report {

using google::protobuf::ListValue;
using google::protobuf::Value;

ListValue numberList(const std::vector<double>& values) {
  ListValue l;
  for (double x : values) l.add_values()->set_number_value(x);
  return l;
}

ListValue numberRows(const std::vector<std::vector<double>>& rows) {
  ListValue l;
  for (const auto& r : rows) *l.add_values()->mutable_list_value() = numberList(r);
  return l;
}

ListValue stringList(const std::vector<std::string>& values) {
  ListValue l;
  for (const auto& s : values) l.add_values()->set_string_value(s);
  return l;
}

ListValue stringRows(const std::vector<std::vector<std::string>>& rows) {
  ListValue l;
  for (const auto& r : rows) *l.add_values()->mutable_list_value() = stringList(r);
  return l;
}

Value null() {
  Value v;
  v.set_null_value(google::protobuf::NULL_VALUE);
  return v;
}

Value listValue(const ListValue& list) {
  Value v;
  *v.mutable_list_value() = list;
  return v;
}

}  // namespace apprentice::report
