// Values of report fields (proto/report.proto): nested JSON arrays for fields of type
// google.protobuf.ListValue (confusion and transition matrices, tables, lists of points), the
// JSON null, and figures that are null when they do not apply.
#pragma once
#include <cmath>
#include <string>
#include <vector>

#include <google/protobuf/struct.pb.h>
#include <google/protobuf/wrappers.pb.h>

namespace apprentice::report {

/// [x0, x1, ...].
google::protobuf::ListValue numberList(const std::vector<double>& values);
/// [[row 0], [row 1], ...]: a matrix (rows may differ in length).
google::protobuf::ListValue numberRows(const std::vector<std::vector<double>>& rows);
/// ["s0", "s1", ...].
google::protobuf::ListValue stringList(const std::vector<std::string>& values);
/// [["s00", ...], ...].
google::protobuf::ListValue stringRows(const std::vector<std::vector<std::string>>& rows);

/// The JSON null.
google::protobuf::Value null();
/// A list as a Value.
google::protobuf::Value listValue(const google::protobuf::ListValue& list);

/// Sets a wrapper field of msg (given by its mutable_ accessor) to v when v is finite; a NaN
/// figure stays unset and prints as null.
template <class M>
void setFinite(M& msg, google::protobuf::DoubleValue* (M::*mutable_field)(), double v) {
  if (std::isfinite(v)) (msg.*mutable_field)()->set_value(v);
}

/// The figure of a wrapper field, NaN when unset (has is the field's has_ accessor's answer).
inline double figure(bool has, const google::protobuf::DoubleValue& v) { return has ? v.value() : NAN; }

}  // namespace apprentice::report
