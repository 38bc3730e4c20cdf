// The key paths of a command's JSON report, checked against the lists in
// tests/cli/report_keys/ (written from each command's output before its report was a message),
// so a key renamed, lost or added by mistake fails a test. A path names every key of every
// object: "rows[].method" is the key "method" of the objects in the array "rows".
#pragma once
#include <fstream>
#include <set>
#include <sstream>
#include <string>

#include <google/protobuf/struct.pb.h>
#include <google/protobuf/util/json_util.h>

namespace apprentice::test {

inline void addKeyPaths(const google::protobuf::Value& v, const std::string& path, std::set<std::string>& out) {
  if (v.has_struct_value()) {
    for (const auto& [key, child] : v.struct_value().fields()) {
      const std::string p = path.empty() ? key : path + "." + key;
      out.insert(p);
      addKeyPaths(child, p, out);
    }
  } else if (v.has_list_value()) {
    for (const auto& child : v.list_value().values()) addKeyPaths(child, path + "[]", out);
  }
}

/// The key paths of a JSON document; empty (and `ok` false) when it is not JSON.
inline std::set<std::string> keyPaths(const std::string& json, bool* ok = nullptr) {
  google::protobuf::Value doc;
  const bool parsed = google::protobuf::util::JsonStringToMessage(json, &doc).ok();
  if (ok) *ok = parsed;
  std::set<std::string> out;
  if (parsed) addKeyPaths(doc, "", out);
  return out;
}

/// The paths listed in tests/cli/report_keys/<name>.txt, one a line.
inline std::set<std::string> expectedKeyPaths(const std::string& name) {
  std::ifstream in(std::string(APPRENTICE_SOURCE_DIR) + "/tests/cli/report_keys/" + name + ".txt");
  std::set<std::string> out;
  for (std::string line; std::getline(in, line);)
    if (!line.empty()) out.insert(line);
  return out;
}

/// The paths in a but not in b, one a line (for a test's failure message).
inline std::string missingFrom(const std::set<std::string>& a, const std::set<std::string>& b) {
  std::ostringstream s;
  for (const auto& p : a)
    if (!b.count(p)) s << "  " << p << "\n";
  return s.str();
}

}  // namespace apprentice::test
