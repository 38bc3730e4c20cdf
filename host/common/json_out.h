// Building JSON output for `--json` flags and files whose keys an issue fixes, on top of
// google.protobuf.Value (so null, nested arrays and objects all print correctly).
#pragma once
#include <initializer_list>
#include <string>
#include <vector>

#include <google/protobuf/struct.pb.h>

namespace apprentice::json {

using Value = google::protobuf::Value;
using Object = google::protobuf::Struct;

Value null();
Value number(double v);
Value boolean(bool v);
Value string(const std::string& s);
Value array(const std::vector<Value>& items);
Value numbers(const std::vector<double>& v);
Value object(const Object& o);
/// Sets key in o (later sets replace earlier ones).
void set(Object& o, const std::string& key, const Value& v);
/// The document as JSON text; keys in insertion-independent (sorted) order.
std::string print(const Object& o, bool pretty = true);

}  // namespace apprentice::json
