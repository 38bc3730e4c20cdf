#include "host/task/task_model.h"

#include <cmath>
#include <iomanip>
#include <map>
#include <set>
#include <sstream>

#include "common/error.h"
#include "host/common/report_values.h"
#include "host/task/task_planning.h"

namespace apprentice::task {

using google::protobuf::Struct;
using google::protobuf::Value;

const GeneratedState& TaskModel::state(const std::string& id, const std::string& what) const {
  for (const GeneratedState& s : states)
    if (s.id == id) return s;
  throw Error(what + ": unknown state '" + id + "'");
}

TaskModel learnTask(const std::vector<DemonstrationRecord>& demos,
                    const StateGenerationOptions& options) {
  TaskModel t;
  StateGeneration sg = generateStates(demos, options);
  std::vector<std::vector<LabelledStep>> labelled;
  for (size_t d = 0; d < sg.sequences.size(); ++d) {
    labelled.emplace_back();
    for (size_t k = 0; k < sg.sequences[d].size(); ++k)
      labelled.back().push_back({sg.sequences[d][k], demos[d].moves[k].object});
  }
  Generalization g = generalizeTask(labelled, /*pick_and_place=*/true);
  t.states = std::move(sg.states);
  t.sequences = std::move(sg.sequences);
  t.constraints = std::move(g.constraints);
  t.goal = std::move(g.goal);
  t.contradictions = std::move(g.contradictions);
  return t;
}

namespace {
// The object a state is relative to, null when absolute.
Value relativeTo(const std::optional<std::string>& object) {
  Value v = report::null();
  if (object) v.set_string_value(*object);
  return v;
}
}  // namespace

Struct taskToJson(const TaskModel& t) {
  Struct doc;
  auto& fields = *doc.mutable_fields();
  auto* states = fields["states"].mutable_list_value();
  for (const GeneratedState& s : t.states) {
    auto& o = *states->add_values()->mutable_struct_value()->mutable_fields();
    o["id"].set_string_value(s.id);
    o["object"].set_string_value(s.object);
    o["position_relative_to"] = relativeTo(s.position_relative_to);
    o["orientation_relative_to"] = relativeTo(s.orientation_relative_to);
    o["x"].set_number_value(s.x_m);
    o["y"].set_number_value(s.y_m);
    o["theta_deg"].set_number_value(s.theta_deg);
    o["samples"].set_number_value(s.samples);
  }
  std::vector<std::vector<std::string>> constraints;
  for (const auto& c : t.constraints) constraints.push_back({c.first, c.second});
  *fields["sequences"].mutable_list_value() = report::stringRows(t.sequences);
  *fields["constraints"].mutable_list_value() = report::stringRows(constraints);
  *fields["goal"].mutable_list_value() = report::stringList(t.goal);
  return doc;
}

namespace {

const Value& field(const Struct& s, const std::string& key, const std::string& where) {
  auto it = s.fields().find(key);
  if (it == s.fields().end()) throw Error(where + ": missing \"" + key + "\"");
  return it->second;
}
const google::protobuf::ListValue& listField(const Struct& s, const std::string& key,
                                             const std::string& where) {
  const Value& v = field(s, key, where);
  if (!v.has_list_value()) throw Error(where + ": \"" + key + "\" must be an array");
  return v.list_value();
}
std::string stringOf(const Value& v, const std::string& where) {
  if (v.kind_case() != Value::kStringValue || v.string_value().empty())
    throw Error(where + " must be a non-empty string");
  return v.string_value();
}
double numberOf(const Value& v, const std::string& where) {
  if (v.kind_case() != Value::kNumberValue) throw Error(where + " must be a number");
  if (!std::isfinite(v.number_value())) throw Error(where + " is not a finite number");
  return v.number_value();
}
std::optional<std::string> refOf(const Struct& s, const std::string& key, const std::string& where) {
  auto it = s.fields().find(key);
  if (it == s.fields().end() || it->second.kind_case() == Value::kNullValue) return std::nullopt;
  return stringOf(it->second, where + "." + key);
}

}  // namespace

TaskModel taskFromJson(const Struct& doc, const std::string& where) {
  TaskModel t;
  const auto& states = listField(doc, "states", where);
  if (states.values_size() == 0) throw Error(where + ": \"states\" is empty");
  std::set<std::string> ids;
  for (int i = 0; i < states.values_size(); ++i) {
    const std::string f = where + ": states[" + std::to_string(i) + "]";
    if (!states.values(i).has_struct_value()) throw Error(f + " must be an object");
    const Struct& s = states.values(i).struct_value();
    GeneratedState st;
    st.id = stringOf(field(s, "id", f), f + ".id");
    if (!ids.insert(st.id).second) throw Error(f + ": duplicate state id '" + st.id + "'");
    st.object = stringOf(field(s, "object", f), f + ".object");
    st.position_relative_to = refOf(s, "position_relative_to", f);
    st.orientation_relative_to = refOf(s, "orientation_relative_to", f);
    for (const auto& r : {st.position_relative_to, st.orientation_relative_to})
      if (r && *r == st.object) throw Error(f + ": state is relative to its own object '" + *r + "'");
    st.x_m = numberOf(field(s, "x", f), f + ".x");
    st.y_m = numberOf(field(s, "y", f), f + ".y");
    st.theta_deg = numberOf(field(s, "theta_deg", f), f + ".theta_deg");
    t.states.push_back(std::move(st));
  }
  auto knownId = [&](const Value& v, const std::string& f) {
    const std::string id = stringOf(v, f);
    if (!ids.count(id)) throw Error(f + ": unknown state '" + id + "'");
    return id;
  };
  if (doc.fields().count("sequences")) {
    const auto& seqs = listField(doc, "sequences", where);
    for (int q = 0; q < seqs.values_size(); ++q) {
      const std::string f = where + ": sequences[" + std::to_string(q) + "]";
      if (!seqs.values(q).has_list_value()) throw Error(f + " must be an array of state ids");
      t.sequences.emplace_back();
      for (int k = 0; k < seqs.values(q).list_value().values_size(); ++k)
        t.sequences.back().push_back(knownId(seqs.values(q).list_value().values(k),
                                             f + "[" + std::to_string(k) + "]"));
    }
  }
  const auto& cons = listField(doc, "constraints", where);
  for (int c = 0; c < cons.values_size(); ++c) {
    const std::string f = where + ": constraints[" + std::to_string(c) + "]";
    if (!cons.values(c).has_list_value() || cons.values(c).list_value().values_size() != 2)
      throw Error(f + " must be [before_id, after_id]");
    const auto& pair = cons.values(c).list_value();
    t.constraints.push_back({knownId(pair.values(0), f + "[0]"), knownId(pair.values(1), f + "[1]")});
    if (t.constraints.back().first == t.constraints.back().second)
      throw Error(f + ": a state cannot come before itself");
  }
  const auto& goal = listField(doc, "goal", where);
  if (goal.values_size() == 0) throw Error(where + ": \"goal\" is empty");
  for (int g = 0; g < goal.values_size(); ++g)
    t.goal.push_back(knownId(goal.values(g), where + ": goal[" + std::to_string(g) + "]"));
  return t;
}

std::vector<std::vector<LabelledStep>> labelledSequencesFromJson(const Struct& doc,
                                                                 const std::string& where) {
  const auto& seqs = listField(doc, "sequences", where);
  if (seqs.values_size() == 0) throw Error(where + ": \"sequences\" is empty");
  std::vector<std::vector<LabelledStep>> out;
  for (int q = 0; q < seqs.values_size(); ++q) {
    const std::string f = where + ": sequences[" + std::to_string(q) + "]";
    if (!seqs.values(q).has_list_value()) throw Error(f + " must be an array of steps");
    const auto& steps = seqs.values(q).list_value();
    if (steps.values_size() == 0) throw Error(f + " is empty");
    out.emplace_back();
    for (int k = 0; k < steps.values_size(); ++k) {
      const std::string sf = f + "[" + std::to_string(k) + "]";
      if (!steps.values(k).has_struct_value()) throw Error(sf + " must be {\"state\", \"object\"}");
      const Struct& s = steps.values(k).struct_value();
      out.back().push_back({stringOf(field(s, "state", sf), sf + ".state"),
                            stringOf(field(s, "object", sf), sf + ".object")});
    }
  }
  return out;
}

namespace {
std::string fixedDigits(double v, int digits) {
  std::ostringstream s;
  s << std::fixed << std::setprecision(digits) << v;
  return s.str();
}
}  // namespace

std::string formatTask(const TaskModel& t) {
  std::ostringstream s;
  s << "State  Object   Rel.pos   Rel.ori   x [m]     y [m]     theta [deg]  samples\n";
  for (const GeneratedState& st : t.states)
    s << std::left << std::setw(7) << st.id << std::setw(9) << st.object << std::setw(10)
      << st.position_relative_to.value_or("-") << std::setw(10)
      << st.orientation_relative_to.value_or("-") << std::setw(10) << fixedDigits(st.x_m, 4)
      << std::setw(10) << fixedDigits(st.y_m, 4) << std::setw(13) << fixedDigits(st.theta_deg, 1)
      << st.samples << "\n";
  for (size_t q = 0; q < t.sequences.size(); ++q) {
    s << "sequence " << q + 1 << ": ";
    for (size_t k = 0; k < t.sequences[q].size(); ++k) s << (k ? "-" : "") << t.sequences[q][k];
    s << "\n";
  }
  s << "constraints (" << t.constraints.size() << "):";
  for (const auto& c : t.constraints) s << " " << c.first << "<" << c.second;
  s << "\ngoal:";
  for (const auto& g : t.goal) s << " " << g;
  s << "\n";
  return s.str();
}

std::vector<Constraint> adviceConstraints(const TaskModel& task, const std::string& advice) {
  // The advice grammar is the planner's (parseAdvice), over a scene of the task's objects
  // in which every object with a goal state has a target.
  Scene scene;
  scene.types.push_back(ObjectType{});
  std::map<std::string, std::vector<std::string>> goals;  // object -> its goal states
  for (const std::string& g : task.goal) goals[task.state(g, "goal").object].push_back(g);
  for (const GeneratedState& st : task.states) {
    if (scene.findObject(st.object) >= 0) continue;
    SceneObject o;
    o.name = st.object;
    o.type = 0;
    if (goals.count(st.object)) o.target = Pose2{};
    scene.objects.push_back(o);
  }
  std::vector<Constraint> out;
  std::set<Constraint> have(task.constraints.begin(), task.constraints.end());
  for (const ObjectOrder& order : parseAdvice(scene, advice))
    for (const std::string& a : goals[scene.objects[order.before].name])
      for (const std::string& b : goals[scene.objects[order.after].name])
        if (have.insert({a, b}).second) out.push_back({a, b});
  return out;
}

}  // namespace apprentice::task
