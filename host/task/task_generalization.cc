#include "host/task/task_generalization.h"

#include <algorithm>
#include <map>
#include <set>

#include "common/error.h"

namespace apprentice::task {

bool labelLess(const std::string& a, const std::string& b) {
  return a.size() != b.size() ? a.size() < b.size() : a < b;
}

Generalization generalizeTask(const std::vector<std::vector<LabelledStep>>& sequences,
                              bool pick_and_place) {
  if (sequences.empty()) throw Error("generalization: no sequences given");
  std::map<std::string, std::string> object_of;
  for (size_t q = 0; q < sequences.size(); ++q) {
    if (sequences[q].empty()) throw Error("generalization: sequence " + std::to_string(q) + " is empty");
    for (const LabelledStep& s : sequences[q]) {
      if (s.state.empty()) throw Error("generalization: sequence " + std::to_string(q) + " has an empty state label");
      if (s.object.empty()) throw Error("generalization: state '" + s.state + "' has no object");
      auto [it, inserted] = object_of.emplace(s.state, s.object);
      if (!inserted && it->second != s.object)
        throw Error("generalization: state '" + s.state + "' is about both '" + it->second +
                    "' and '" + s.object + "'");
    }
  }

  // Initially every pair is constrained to the order it was demonstrated in (5.4.3).
  std::set<Constraint> seen;
  for (const auto& seq : sequences)
    for (size_t i = 0; i < seq.size(); ++i)
      for (size_t j = i + 1; j < seq.size(); ++j)
        if (seq[i].state != seq[j].state) seen.insert({seq[i].state, seq[j].state});

  // Goal: the final state of each object in some demonstration.
  std::set<std::string> goal;
  for (const auto& seq : sequences)
    for (size_t i = 0; i < seq.size(); ++i) {
      bool last = true;
      for (size_t j = i + 1; j < seq.size(); ++j)
        if (seq[j].object == seq[i].object) last = false;
      if (last || !pick_and_place) goal.insert(seq[i].state);
    }

  Generalization g;
  for (const Constraint& c : seen) {
    if (seen.count({c.second, c.first})) {
      if (labelLess(c.first, c.second)) g.contradictions.push_back(c);
      continue;  // contradicting constraints are removed
    }
    if (pick_and_place && (!goal.count(c.first) || !goal.count(c.second))) continue;
    g.constraints.push_back(c);
  }
  for (const auto& [state, object] : object_of)
    (goal.count(state) ? g.goal : g.superseded).push_back(state);
  auto byLabel = [](const Constraint& a, const Constraint& b) {
    return a.first != b.first ? labelLess(a.first, b.first) : labelLess(a.second, b.second);
  };
  std::sort(g.constraints.begin(), g.constraints.end(), byLabel);
  std::sort(g.contradictions.begin(), g.contradictions.end(), byLabel);
  std::sort(g.goal.begin(), g.goal.end(), labelLess);
  std::sort(g.superseded.begin(), g.superseded.end(), labelLess);
  return g;
}

}  // namespace apprentice::task
