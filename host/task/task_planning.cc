#include "host/task/task_planning.h"

#include <algorithm>
#include <cctype>
#include <chrono>
#include <functional>
#include <map>
#include <sstream>

#include "common/error.h"

namespace apprentice::task {

namespace {
std::vector<std::string> words(const std::string& s) {
  std::istringstream in(s);
  std::vector<std::string> w;
  for (std::string t; in >> t;) w.push_back(t);
  return w;
}
std::string lower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}
}  // namespace

std::vector<ObjectOrder> parseAdvice(const Scene& scene, const std::string& advice) {
  std::vector<ObjectOrder> out;
  std::string clause;
  std::vector<std::string> clauses;
  for (char c : advice + ",") {
    if (c == ',' || c == ';') {
      clauses.push_back(clause);
      clause.clear();
    } else {
      clause += c;
    }
  }
  bool any = false;
  for (const std::string& cl : clauses) {
    const auto w = words(cl);
    if (w.empty()) continue;
    any = true;
    const std::string what = "advice \"" + cl + "\"";
    auto target = [&](const std::string& name) {
      const int o = scene.objectIndex(name, what);
      if (!scene.objects[o].target)
        throw Error(what + ": '" + name + "' has no target location");
      return o;
    };
    if (w.size() == 2 && lower(w[1]) == "first") {
      const int x = target(w[0]);
      for (int o = 0; o < static_cast<int>(scene.objects.size()); ++o)
        if (o != x && scene.objects[o].target) out.push_back({x, o});
    } else if (w.size() == 3 && lower(w[1]) == "before") {
      const int x = target(w[0]), y = target(w[2]);
      if (x == y) throw Error(what + ": an object cannot come before itself");
      out.push_back({x, y});
    } else {
      throw Error(what + ": not understood (use \"X first\" or \"X before Y\")");
    }
  }
  if (!any) throw Error("advice is empty");
  return out;
}

std::vector<ObjectOrder> applyTask(Scene& scene, const TaskModel& task) {
  // One goal state per object.
  std::map<std::string, std::string> goal_of;  // object -> state id
  for (const std::string& id : task.goal) {
    const GeneratedState& s = task.state(id, "task goal");
    scene.objectIndex(s.object, "task state '" + id + "'");
    auto ends = [&](const std::string& sid) {
      int n = 0;
      for (const auto& q : task.sequences) {
        for (auto it = q.rbegin(); it != q.rend(); ++it)
          if (task.state(*it, "task sequence").object == s.object) {
            n += *it == sid ? 1 : 0;
            break;
          }
      }
      return n;
    };
    auto it = goal_of.find(s.object);
    if (it == goal_of.end() || ends(id) > ends(it->second) ||
        (ends(id) == ends(it->second) && labelLess(id, it->second)))
      goal_of[s.object] = id;
  }
  for (const GeneratedState& s : task.states)
    for (const auto& r : {s.position_relative_to, s.orientation_relative_to})
      if (r) scene.objectIndex(*r, "task state '" + s.id + "' reference");

  // Resolve targets, references first (world-frame offsets, section 5.4.2).
  std::map<std::string, int> mark;  // 1 = in progress, 2 = done
  std::function<Pose2(const std::string&)> resolve = [&](const std::string& object) -> Pose2 {
    const int o = scene.objectIndex(object, "task");
    auto g = goal_of.find(object);
    if (g == goal_of.end())
      return scene.objects[o].target ? *scene.objects[o].target : scene.objects[o].pose;
    if (mark[object] == 2) return *scene.objects[o].target;
    if (mark[object] == 1) throw Error("task: goal states reference each other in a cycle through '" + object + "'");
    mark[object] = 1;
    const GeneratedState& s = task.state(g->second, "task goal");
    Pose2 p{s.x_m, s.y_m, degToRad(s.theta_deg)};
    if (s.position_relative_to) {
      const Pose2 r = resolve(*s.position_relative_to);
      p.x_m += r.x_m;
      p.y_m += r.y_m;
    }
    if (s.orientation_relative_to) p.theta_rad += resolve(*s.orientation_relative_to).theta_rad;
    p.theta_rad = wrapAngle_rad(p.theta_rad);
    scene.objects[o].target = p;
    mark[object] = 2;
    return p;
  };
  for (const auto& [object, id] : goal_of) resolve(object);

  std::vector<ObjectOrder> orders;
  for (const Constraint& c : task.constraints) {
    const GeneratedState& a = task.state(c.first, "task constraint");
    const GeneratedState& b = task.state(c.second, "task constraint");
    if (goal_of[a.object] != a.id || goal_of[b.object] != b.id || a.object == b.object) continue;
    orders.push_back({scene.objectIndex(a.object, "task"), scene.objectIndex(b.object, "task")});
  }
  return orders;
}

namespace {

// A cycle among the orders, as "a before b before a", or "".
std::string findCycle(const Scene& scene, const std::vector<ObjectOrder>& orders) {
  const int n = static_cast<int>(scene.objects.size());
  std::vector<std::vector<int>> next(n);
  for (const ObjectOrder& o : orders) next[o.before].push_back(o.after);
  std::vector<int> state(n, 0), stack;
  std::string cycle;
  std::function<bool(int)> dfs = [&](int v) {
    state[v] = 1;
    stack.push_back(v);
    for (int w : next[v]) {
      if (state[w] == 1) {
        auto it = std::find(stack.begin(), stack.end(), w);
        for (; it != stack.end(); ++it) cycle += scene.objects[*it].name + " before ";
        cycle += scene.objects[w].name;
        return true;
      }
      if (state[w] == 0 && dfs(w)) return true;
    }
    stack.pop_back();
    state[v] = 2;
    return false;
  };
  for (int v = 0; v < n; ++v)
    if (state[v] == 0 && dfs(v)) return cycle;
  return "";
}

std::string precheck(const PlanningProblem& p) {
  const Scene& sc = p.scene();
  for (int o = 0; o < p.numObjects(); ++o) {
    const std::string& name = sc.objects[o].name;
    if (!p.hasTarget(o)) continue;
    bool any = false;
    for (int g = 0; g < p.numGrasps(o); ++g) any = any || p.graspable(o, 1, g);
    if (!any) return "target of '" + name + "' is unreachable (no grasp can reach it)";
    if (p.initialSlot(o) == 0) {
      any = false;
      for (int g = 0; g < p.numGrasps(o); ++g) any = any || p.graspable(o, 0, g);
      if (!any) return "'" + name + "' cannot be grasped where it stands (out of reach)";
    }
  }
  for (int a = 0; a < p.numObjects(); ++a)
    for (int b = a + 1; b < p.numObjects(); ++b) {
      if (!p.hasTarget(a) || !p.hasTarget(b)) continue;
      const ObjectType& ta = sc.typeOf(a);
      const ObjectType& tb = sc.typeOf(b);
      if (footprintsOverlap(slotPose(p, a, 1), ta.size_m, slotPose(p, b, 1), tb.size_m))
        return "targets of '" + sc.objects[a].name + "' and '" + sc.objects[b].name +
               "' overlap: blocked for good";
      // Whichever is placed second must have a grasp clear of the first.
      bool a_last = false, b_last = false;
      for (int g = 0; g < p.numGrasps(a); ++g)
        a_last = a_last || (p.graspable(a, 1, g) && !p.collision(a, 1, g, b, 1));
      for (int g = 0; g < p.numGrasps(b); ++g)
        b_last = b_last || (p.graspable(b, 1, g) && !p.collision(b, 1, g, a, 1));
      if (!a_last && !b_last)
        return "targets of '" + sc.objects[a].name + "' and '" + sc.objects[b].name +
               "' block each other for good (every grasp at one collides with the other)";
    }
  return "";
}

}  // namespace

TaskPlan planTask(const Scene& scene, const std::vector<ObjectOrder>& orders,
                  const SearchOptions& options) {
  TaskPlan tp;
  const std::string cycle = findCycle(scene, orders);
  const auto t0 = std::chrono::steady_clock::now();
  tp.problem = std::make_unique<PlanningProblem>(scene, orders);
  tp.grounding_time_ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  if (!cycle.empty()) {
    tp.reason = "contradictory constraints or advice: " + cycle;
    return tp;
  }
  tp.reason = precheck(*tp.problem);
  if (!tp.reason.empty()) return tp;
  tp.result = plan(*tp.problem, options);
  tp.searched = true;
  if (!tp.result.found) tp.reason = tp.result.reason;
  return tp;
}

std::vector<PlanStep> planStepsFromJson(const PlanningProblem& p, const google::protobuf::Struct& doc,
                                        const std::string& where) {
  auto it = doc.fields().find("plan");
  if (it == doc.fields().end() || !it->second.has_list_value())
    throw Error(where + ": \"plan\" must be an array of steps");
  std::vector<PlanStep> steps;
  const auto& list = it->second.list_value();
  for (int i = 0; i < list.values_size(); ++i) {
    const std::string f = where + ": plan[" + std::to_string(i) + "]";
    if (!list.values(i).has_struct_value()) throw Error(f + " must be an object");
    const auto& st = list.values(i).struct_value();
    auto str = [&](const std::string& key) {
      auto k = st.fields().find(key);
      if (k == st.fields().end() || k->second.kind_case() != google::protobuf::Value::kStringValue)
        throw Error(f + ": \"" + key + "\" must be a string");
      return k->second.string_value();
    };
    PlanStep s;
    const std::string op = str("op");
    if (op == "pickUp") s.op = Op::kPickUp;
    else if (op == "putDown") s.op = Op::kPutDown;
    else throw Error(f + ": unknown op '" + op + "' (pickUp or putDown)");
    s.object = p.scene().objectIndex(str("object"), f);
    const std::string loc = str("location");
    for (size_t l = 0; l < p.locations().size(); ++l)
      if (p.locations()[l].name == loc) s.location = static_cast<int>(l);
    if (s.location < 0) throw Error(f + ": unknown location '" + loc + "'");
    const std::string grasp = str("grasp");
    for (int g = 0; g < p.numGrasps(s.object); ++g)
      if (p.graspName(s.object, g) == grasp) s.grasp = g;
    if (s.grasp < 0)
      throw Error(f + ": unknown grasp '" + grasp + "' for object '" +
                  p.scene().objects[s.object].name + "'");
    steps.push_back(s);
  }
  return steps;
}

}  // namespace apprentice::task
