#include "host/teaching/teaching_script.h"

#include <cmath>
#include <filesystem>
#include <set>

#include "common/error.h"
#include "common/files.h"
#include "proto/teaching.pb.h"

namespace apprentice::teaching {

TeachingScript scriptFromJson(const std::string& text, const std::string& where, const std::string& base_dir) {
  TeachingScriptFile file;
  parseJson(text, file, where);
  TeachingScript s;
  const google::protobuf::Value& scene = file.scene();
  if (scene.kind_case() == google::protobuf::Value::kStringValue) {
    std::filesystem::path p(scene.string_value());
    if (p.is_relative()) p = std::filesystem::path(base_dir) / p;
    readJsonFile(p.string(), s.scene);
  } else if (scene.kind_case() == google::protobuf::Value::kStructValue) {
    parseJson(toJson(scene.struct_value(), false), s.scene, where + ": scene");
  } else {
    throw Error(where + ": \"scene\" must be a scene file's path or an inline scene");
  }
  if (file.moves_size() == 0) throw Error(where + ": \"moves\" is empty: the person has nothing to show");
  std::set<std::string> names;
  for (const auto& o : s.scene.objects()) names.insert(o.name());
  for (int i = 0; i < file.moves_size(); ++i) {
    const sim::DemonstrationMove& m = file.moves(i);
    const std::string at = where + ": moves[" + std::to_string(i) + "]";
    if (!names.count(m.object()))
      throw Error(at + ": unknown object '" + m.object() + "' (the scene has " + std::to_string(names.size()) +
                  " object(s))");
    if (!std::isfinite(m.x()) || !std::isfinite(m.y()) || !std::isfinite(m.theta_deg()))
      throw Error(at + ": x, y and theta_deg must be finite numbers");
    s.moves.push_back(m);
  }
  return s;
}

TeachingScript loadScript(const std::string& path) {
  return scriptFromJson(readFile(path), path, std::filesystem::path(path).parent_path().string());
}

}  // namespace apprentice::teaching
