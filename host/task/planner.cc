#include "host/task/planner.h"

#include <algorithm>
#include <chrono>
#include <deque>
#include <queue>

#include "common/error.h"

namespace apprentice::task {

const char* opName(Op op) { return op == Op::kPickUp ? "pickUp" : "putDown"; }

SearchMethod parseSearchMethod(const std::string& name) {
  if (name == "bfs") return SearchMethod::kBreadthFirst;
  if (name == "astar") return SearchMethod::kAStar;
  if (name == "weighted") return SearchMethod::kWeightedAStar;
  if (name == "greedy") return SearchMethod::kGreedy;
  if (name == "auto") return SearchMethod::kAuto;
  throw Error("unknown search method '" + name + "' (use bfs, astar, weighted, greedy or auto)");
}

const char* searchMethodName(SearchMethod m) {
  switch (m) {
    case SearchMethod::kBreadthFirst: return "bfs";
    case SearchMethod::kAStar: return "astar";
    case SearchMethod::kWeightedAStar: return "weighted";
    case SearchMethod::kGreedy: return "greedy";
    case SearchMethod::kAuto: return "auto";
  }
  return "?";
}

std::string formatStep(const PlanningProblem& p, const PlanStep& s) {
  return std::string(opName(s.op)) + "(" + p.scene().objects.at(s.object).name + ", " +
         p.locations().at(s.location).name + ", " + p.graspName(s.object, s.grasp) + ")";
}

namespace {

int bitsFor(int values) {
  int b = 1;
  while ((1 << b) < values) ++b;
  return b;
}

// The world state of the search, unpacked: each object's slot (kHeld when in the hand), the
// grasp in use, and which mustOccurBefore facts are still pending.
struct World {
  std::vector<int> slot;
  int held = -1;        // object in the hand, -1: handEmpty
  int held_grasp = 0;
  std::vector<uint8_t> pending;
};

// Packs a World into a fixed number of 64-bit words: slots, held grasp, pending bits.
class Packer {
 public:
  explicit Packer(const PlanningProblem& p)
      : n_(p.numObjects()), held_slot_(p.numSlots()), slot_bits_(bitsFor(p.numSlots() + 1)),
        grasp_bits_(bitsFor(p.maxGrasps())), c_(static_cast<int>(p.constraints().size())) {
    const int bits = n_ * slot_bits_ + grasp_bits_ + c_;
    words_ = (bits + 63) / 64;
  }
  int words() const { return words_; }
  int heldSlot() const { return held_slot_; }
  void pack(const World& w, uint64_t* out) const {
    std::fill(out, out + words_, 0);
    int pos = 0;
    for (int o = 0; o < n_; ++o) put(out, pos, slot_bits_, w.held == o ? held_slot_ : w.slot[o]);
    put(out, pos, grasp_bits_, w.held >= 0 ? w.held_grasp : 0);
    for (int c = 0; c < c_; ++c) put(out, pos, 1, w.pending[c]);
  }
  void unpack(const uint64_t* in, World& w) const {
    w.slot.resize(n_);
    w.pending.resize(c_);
    w.held = -1;
    int pos = 0;
    for (int o = 0; o < n_; ++o) {
      w.slot[o] = static_cast<int>(get(in, pos, slot_bits_));
      if (w.slot[o] == held_slot_) w.held = o;
    }
    w.held_grasp = static_cast<int>(get(in, pos, grasp_bits_));
    for (int c = 0; c < c_; ++c) w.pending[c] = static_cast<uint8_t>(get(in, pos, 1));
  }

 private:
  static void put(uint64_t* out, int& pos, int bits, uint64_t v) {
    for (int b = 0; b < bits; ++b, ++pos)
      if ((v >> b) & 1u) out[pos / 64] |= uint64_t{1} << (pos % 64);
  }
  static uint64_t get(const uint64_t* in, int& pos, int bits) {
    uint64_t v = 0;
    for (int b = 0; b < bits; ++b, ++pos) v |= ((in[pos / 64] >> (pos % 64)) & 1u) << b;
    return v;
  }
  int n_, held_slot_, slot_bits_, grasp_bits_, c_;
  int words_ = 1;
};

// Open-addressing set of packed states stored contiguously; ids are insertion order.
class StateTable {
 public:
  explicit StateTable(int words) : words_(words) { slots_.assign(1024, -1); }
  int64_t size() const { return static_cast<int64_t>(pool_.size() / words_); }
  const uint64_t* state(int64_t id) const { return &pool_[static_cast<size_t>(id) * words_]; }
  // Returns {id, inserted}.
  std::pair<int64_t, bool> insert(const uint64_t* s) {
    if ((size() + 1) * 2 > static_cast<int64_t>(slots_.size())) grow();
    size_t i = hash(s) & (slots_.size() - 1);
    while (slots_[i] >= 0) {
      if (std::equal(s, s + words_, state(slots_[i]))) return {slots_[i], false};
      i = (i + 1) & (slots_.size() - 1);
    }
    const int64_t id = size();
    pool_.insert(pool_.end(), s, s + words_);
    slots_[i] = id;
    return {id, true};
  }

 private:
  size_t hash(const uint64_t* s) const {
    uint64_t h = 0x9e3779b97f4a7c15ull;
    for (int k = 0; k < words_; ++k) {
      h ^= s[k] + 0x9e3779b97f4a7c15ull + (h << 6) + (h >> 2);
      h *= 0xff51afd7ed558ccdull;
      h ^= h >> 33;
    }
    return static_cast<size_t>(h);
  }
  void grow() {
    std::vector<int64_t> old(slots_.size() * 2, -1);
    old.swap(slots_);
    for (int64_t id = 0; id < size(); ++id) {
      size_t i = hash(state(id)) & (slots_.size() - 1);
      while (slots_[i] >= 0) i = (i + 1) & (slots_.size() - 1);
      slots_[i] = id;
    }
  }
  int words_;
  std::vector<uint64_t> pool_;
  std::vector<int64_t> slots_;
};

int heuristic(const PlanningProblem& p, const World& w) {
  int h = 0;
  for (int o = 0; o < p.numObjects(); ++o) {
    if (w.held == o) h += 1;  // at least a putDown
    else if (p.hasTarget(o) && w.slot[o] != 1) h += 2;  // at least pickUp + putDown
  }
  return h;
}

bool isGoal(const PlanningProblem& p, const World& w) {
  if (w.held >= 0) return false;
  for (int o = 0; o < p.numObjects(); ++o)
    if (p.hasTarget(o) && w.slot[o] != 1) return false;
  return true;
}

// No other object stands at a slot colliding with grasp g applied to o at slot.
bool clearOf(const PlanningProblem& p, const World& w, int o, int slot, int g) {
  const uint64_t* mask = p.blockers(o, slot, g);
  for (int o2 = 0; o2 < p.numObjects(); ++o2) {
    if (o2 == o || o2 == w.held) continue;
    if ((mask[o2] >> w.slot[o2]) & 1u) return false;
  }
  return true;
}

// Calls f(step, successor) for every applicable action (preconditions of section 5.3).
template <typename F>
void forEachSuccessor(const PlanningProblem& p, const World& w, World& next, F&& f) {
  const int n = p.numObjects();
  if (w.held < 0) {
    // pickUp(o, l, g): handEmpty ∧ objAtLoc(o, l) ∧ graspable(l, g) ∧ ¬collision.
    for (int o = 0; o < n; ++o)
      for (int g = 0; g < p.numGrasps(o); ++g) {
        if (!p.graspable(o, w.slot[o], g) || !clearOf(p, w, o, w.slot[o], g)) continue;
        next = w;
        next.held = o;
        next.held_grasp = g;
        f(PlanStep{Op::kPickUp, o, p.slotLocation(o, w.slot[o]), g}, next);
      }
    return;
  }
  // putDown(o, l, g): holding(o) ∧ graspable(l, g) ∧ l free ∧ ¬collision ∧ no pending
  // mustOccurBefore(·, ·, o, l). The grasp is the one the object was picked up with.
  const int o = w.held, g = w.held_grasp;
  for (int s = 0; s < p.numSlots(); ++s) {
    const int loc = p.slotLocation(o, s);
    if (loc < 0 || !p.graspable(o, s, g)) continue;
    bool occupied = false;
    if (s >= 2)
      for (int o2 = 0; o2 < n; ++o2)
        if (o2 != o && w.slot[o2] == s) occupied = true;
    if (occupied || !clearOf(p, w, o, s, g)) continue;
    bool blocked = false;
    for (size_t c = 0; c < p.constraints().size(); ++c)
      if (w.pending[c] && p.constraints()[c].object_after == o &&
          p.constraints()[c].location_after == loc)
        blocked = true;
    if (blocked) continue;
    next = w;
    next.held = -1;
    next.slot[o] = s;
    for (size_t c = 0; c < p.constraints().size(); ++c)
      if (p.constraints()[c].object_before == o && p.constraints()[c].location_before == loc)
        next.pending[c] = 0;  // effect: ∀(obj, loc) ¬mustOccurBefore(o, l, obj, loc)
    f(PlanStep{Op::kPutDown, o, loc, g}, next);
  }
}

World initialWorld(const PlanningProblem& p) {
  World w;
  for (int o = 0; o < p.numObjects(); ++o) w.slot.push_back(p.initialSlot(o));
  w.pending.assign(p.constraints().size(), 1);
  return w;
}

struct Node {
  int64_t parent;
  PlanStep step;
  int32_t g;
};

}  // namespace

int initialHeuristic(const PlanningProblem& problem) {
  return heuristic(problem, initialWorld(problem));
}

PlanResult plan(const PlanningProblem& p, const SearchOptions& options) {
  const auto t0 = std::chrono::steady_clock::now();
  PlanResult r;
  r.method = options.method;
  if (r.method == SearchMethod::kAuto) {
    int with_targets = 0;
    for (int o = 0; o < p.numObjects(); ++o) with_targets += p.hasTarget(o) ? 1 : 0;
    r.method = with_targets <= options.optimal_up_to_objects ? SearchMethod::kAStar
                                                            : SearchMethod::kWeightedAStar;
  }
  if (!(options.weight >= 1.0)) throw Error("search weight must be >= 1");
  const double w = r.method == SearchMethod::kAStar ? 1.0 : options.weight;

  const Packer packer(p);
  StateTable table(packer.words());
  std::vector<Node> nodes;
  std::vector<uint64_t> buf(packer.words());
  World cur, next;

  const World start = initialWorld(p);
  packer.pack(start, buf.data());
  table.insert(buf.data());
  nodes.push_back({-1, {}, 0});

  int64_t goal = -1;
  if (isGoal(p, start)) goal = 0;

  // Open list: breadth-first FIFO, or a priority queue on f (ties: deeper first).
  struct Entry {
    double f;
    int32_t g;
    int64_t id;
    bool operator<(const Entry& o) const { return f != o.f ? f > o.f : g < o.g; }
  };
  std::deque<int64_t> fifo;
  std::priority_queue<Entry> open;
  std::vector<uint8_t> closed;
  auto priority = [&](int g, int h) {
    return r.method == SearchMethod::kGreedy ? static_cast<double>(h) + 1e-6 * g : g + w * h;
  };
  if (r.method == SearchMethod::kBreadthFirst) fifo.push_back(0);
  else open.push({priority(0, heuristic(p, start)), 0, 0});

  while (goal < 0) {
    int64_t id;
    if (r.method == SearchMethod::kBreadthFirst) {
      if (fifo.empty()) break;
      id = fifo.front();
      fifo.pop_front();
    } else {
      if (open.empty()) break;
      const Entry e = open.top();
      open.pop();
      id = e.id;
      if (e.g != nodes[id].g) continue;  // stale entry, a shorter path was found
      if (static_cast<size_t>(id) < closed.size() && closed[id]) continue;
    }
    if (closed.size() <= static_cast<size_t>(id)) closed.resize(nodes.size(), 0);
    closed[id] = 1;
    packer.unpack(table.state(id), cur);
    if (r.method != SearchMethod::kBreadthFirst && isGoal(p, cur)) { goal = id; break; }
    ++r.expanded_states;
    const int g = nodes[id].g + 1;
    bool stop = false;
    forEachSuccessor(p, cur, next, [&](const PlanStep& step, const World& s) {
      if (stop) return;
      packer.pack(s, buf.data());
      const auto [sid, inserted] = table.insert(buf.data());
      if (inserted) {
        nodes.push_back({id, step, g});
        if (r.method == SearchMethod::kBreadthFirst) {
          if (isGoal(p, s)) { goal = sid; stop = true; return; }
          fifo.push_back(sid);
        } else {
          open.push({priority(g, heuristic(p, s)), g, sid});
        }
      } else if (r.method == SearchMethod::kAStar && g < nodes[sid].g) {
        // A* with a consistent h never needs this for closed nodes; it keeps open ones exact.
        nodes[sid] = {id, step, g};
        if (static_cast<size_t>(sid) < closed.size()) closed[sid] = 0;
        open.push({priority(g, heuristic(p, s)), g, sid});
      }
    });
    if (table.size() > options.max_states) { r.gave_up = true; break; }
  }
  r.stored_states = table.size();
  if (goal >= 0) {
    r.found = true;
    for (int64_t id = goal; nodes[id].parent >= 0; id = nodes[id].parent) r.steps.push_back(nodes[id].step);
    std::reverse(r.steps.begin(), r.steps.end());
  } else if (r.gave_up) {
    r.reason = "search gave up after storing " + std::to_string(r.stored_states) +
               " states (max_states)";
  } else {
    r.reason = "no sequence of moves reaches the goal: all " + std::to_string(r.stored_states) +
               " reachable states explored (a target is blocked for good or unreachable)";
  }
  r.search_time_ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  return r;
}

Validation validatePlan(const PlanningProblem& p, const std::vector<PlanStep>& steps) {
  // World as the thesis's predicates: objAtLoc as object -> location id, holding, pending.
  const int n = p.numObjects();
  std::vector<int> at(n);
  for (int o = 0; o < n; ++o) at[o] = p.slotLocation(o, p.initialSlot(o));
  int holding = -1, holding_grasp = -1;
  std::vector<MustOccurBefore> pending = p.constraints();
  auto fail = [&](size_t i, const std::string& why) {
    Validation v;
    v.failed_step = static_cast<int>(i);
    v.reason = "step " + std::to_string(i + 1) + " " +
               (i < steps.size() ? formatStep(p, steps[i]) : std::string("(end)")) + ": " + why;
    return v;
  };
  auto collisionWith = [&](int o, int loc, int g) -> std::string {
    const int s1 = p.slotOf(o, loc);
    for (int o2 = 0; o2 < n; ++o2) {
      if (o2 == o || at[o2] < 0) continue;
      if (p.collision(o, s1, g, o2, p.slotOf(o2, at[o2])))
        return "collision with " + p.scene().objects[o2].name + " at " + p.locations()[at[o2]].name;
    }
    return "";
  };
  for (size_t i = 0; i < steps.size(); ++i) {
    const PlanStep& s = steps[i];
    if (s.object < 0 || s.object >= n) return fail(i, "unknown object");
    if (s.grasp < 0 || s.grasp >= p.numGrasps(s.object)) return fail(i, "unknown grasp");
    if (s.location < 0 || s.location >= static_cast<int>(p.locations().size()))
      return fail(i, "unknown location");
    const int slot = p.slotOf(s.object, s.location);
    if (slot < 0) return fail(i, "the object may not stand at this location");
    if (!p.graspable(s.object, slot, s.grasp)) return fail(i, "not graspable(l, g): out of reach");
    if (s.op == Op::kPickUp) {
      if (holding >= 0) return fail(i, "not handEmpty");
      if (at[s.object] != s.location) return fail(i, "not objAtLoc(o, l)");
      const std::string c = collisionWith(s.object, s.location, s.grasp);
      if (!c.empty()) return fail(i, c);
      holding = s.object;
      holding_grasp = s.grasp;
      at[s.object] = -1;
    } else {
      if (holding != s.object) return fail(i, "not holding(o)");
      if (holding_grasp != s.grasp) return fail(i, "grasp differs from the one picked up with");
      for (int o2 = 0; o2 < n; ++o2)
        if (at[o2] == s.location) return fail(i, "location occupied by " + p.scene().objects[o2].name);
      const std::string c = collisionWith(s.object, s.location, s.grasp);
      if (!c.empty()) return fail(i, c);
      for (const MustOccurBefore& m : pending)
        if (m.object_after == s.object && m.location_after == s.location)
          return fail(i, "mustOccurBefore(" + p.scene().objects[m.object_before].name + ", " +
                             p.locations()[m.location_before].name + ", ...) not yet met");
      holding = -1;
      at[s.object] = s.location;
      pending.erase(std::remove_if(pending.begin(), pending.end(),
                                   [&](const MustOccurBefore& m) {
                                     return m.object_before == s.object &&
                                            m.location_before == s.location;
                                   }),
                    pending.end());
    }
  }
  if (holding >= 0) return fail(steps.size(), "goal not reached: hand not empty");
  for (int o = 0; o < n; ++o)
    if (p.hasTarget(o) && at[o] != p.slotLocation(o, 1))
      return fail(steps.size(), "goal not reached: " + p.scene().objects[o].name + " not at its target");
  Validation v;
  v.valid = true;
  v.failed_step = static_cast<int>(steps.size());
  return v;
}

}  // namespace apprentice::task
