#include "host/task/pddl.h"

#include <cctype>
#include <sstream>

namespace apprentice::task {

std::string pddlName(const std::string& name) {
  std::string out;
  for (char c : name)
    out += std::isalnum(static_cast<unsigned char>(c)) || c == '-' || c == '_'
               ? static_cast<char>(std::tolower(static_cast<unsigned char>(c)))
               : '_';
  if (out.empty() || !std::isalpha(static_cast<unsigned char>(out[0]))) out = "n" + out;
  return out;
}

std::string pddlDomain() {
  return R"((define (domain apprentice-pick-and-place)
  ; Ekvall 2007, section 5.3: operators pickUp(o, l, g) and putDown(o, l, g).
  (:requirements :strips :typing :negative-preconditions :existential-preconditions
                 :universal-preconditions :conditional-effects)
  (:types object location grasp)
  (:predicates
    (handEmpty)
    (holding ?o - object)
    (holdingWith ?o - object ?g - grasp)
    (objAtLoc ?o - object ?l - location)
    (graspable ?o - object ?l - location ?g - grasp)
    (collision ?o1 - object ?l1 - location ?g - grasp ?o2 - object ?l2 - location)
    (mustOccurBefore ?o1 - object ?l1 - location ?o2 - object ?l2 - location)
    (locFor ?o - object ?l - location)
    (hasGrasp ?o - object ?g - grasp))
  (:action pickUp
    :parameters (?o - object ?l - location ?g - grasp)
    :precondition (and (handEmpty) (objAtLoc ?o ?l) (hasGrasp ?o ?g) (graspable ?o ?l ?g)
                       (not (exists (?o2 - object ?l2 - location)
                              (and (objAtLoc ?o2 ?l2) (collision ?o ?l ?g ?o2 ?l2)))))
    :effect (and (holding ?o) (holdingWith ?o ?g) (not (handEmpty)) (not (objAtLoc ?o ?l))))
  (:action putDown
    :parameters (?o - object ?l - location ?g - grasp)
    :precondition (and (holding ?o) (holdingWith ?o ?g) (locFor ?o ?l) (graspable ?o ?l ?g)
                       (not (exists (?o2 - object) (objAtLoc ?o2 ?l)))
                       (not (exists (?o2 - object ?l2 - location)
                              (and (objAtLoc ?o2 ?l2) (collision ?o ?l ?g ?o2 ?l2))))
                       (not (exists (?o1 - object ?l1 - location) (mustOccurBefore ?o1 ?l1 ?o ?l))))
    :effect (and (handEmpty) (not (holding ?o)) (not (holdingWith ?o ?g)) (objAtLoc ?o ?l)
                 (forall (?o2 - object ?l2 - location) (not (mustOccurBefore ?o ?l ?o2 ?l2))))))
)";
}

std::string pddlProblem(const PlanningProblem& p, const std::string& name) {
  const Scene& sc = p.scene();
  const int n = p.numObjects();
  auto obj = [&](int o) { return pddlName(sc.objects[o].name); };
  auto loc = [&](int l) { return pddlName(p.locations()[l].name); };
  std::ostringstream s;
  s << "(define (problem " << pddlName(name) << ")\n  (:domain apprentice-pick-and-place)\n";
  s << "  (:objects\n   ";
  for (int o = 0; o < n; ++o) s << " " << obj(o);
  s << " - object\n   ";
  for (size_t l = 0; l < p.locations().size(); ++l) s << " " << loc(static_cast<int>(l));
  s << " - location\n   ";
  for (const ObjectType& t : sc.types)
    for (const Grasp& g : t.grasps) s << " " << pddlName(g.name);
  s << " - grasp)\n  (:init\n    (handEmpty)\n";
  for (int o = 0; o < n; ++o)
    s << "    (objAtLoc " << obj(o) << " " << loc(p.slotLocation(o, p.initialSlot(o))) << ")\n";
  for (int o = 0; o < n; ++o)
    for (int g = 0; g < p.numGrasps(o); ++g)
      s << "    (hasGrasp " << obj(o) << " " << pddlName(p.graspName(o, g)) << ")\n";
  for (int o = 0; o < n; ++o)
    for (int sl = 0; sl < p.numSlots(); ++sl) {
      const int l = p.slotLocation(o, sl);
      if (l < 0) continue;
      s << "    (locFor " << obj(o) << " " << loc(l) << ")\n";
      for (int g = 0; g < p.numGrasps(o); ++g)
        if (p.graspable(o, sl, g))
          s << "    (graspable " << obj(o) << " " << loc(l) << " " << pddlName(p.graspName(o, g)) << ")\n";
    }
  for (int o1 = 0; o1 < n; ++o1)
    for (int s1 = 0; s1 < p.numSlots(); ++s1) {
      if (p.slotLocation(o1, s1) < 0) continue;
      for (int g = 0; g < p.numGrasps(o1); ++g)
        for (int o2 = 0; o2 < n; ++o2)
          for (int s2 = 0; s2 < p.numSlots(); ++s2)
            if (o2 != o1 && p.slotLocation(o2, s2) >= 0 && p.collision(o1, s1, g, o2, s2))
              s << "    (collision " << obj(o1) << " " << loc(p.slotLocation(o1, s1)) << " "
                << pddlName(p.graspName(o1, g)) << " " << obj(o2) << " "
                << loc(p.slotLocation(o2, s2)) << ")\n";
    }
  for (const MustOccurBefore& m : p.constraints())
    s << "    (mustOccurBefore " << obj(m.object_before) << " " << loc(m.location_before) << " "
      << obj(m.object_after) << " " << loc(m.location_after) << ")\n";
  s << "  )\n  (:goal (and (handEmpty)";
  for (int o = 0; o < n; ++o)
    if (p.hasTarget(o)) s << "\n    (objAtLoc " << obj(o) << " " << loc(p.slotLocation(o, 1)) << ")";
  s << ")))\n";
  return s.str();
}

std::string pddlPlan(const PlanningProblem& p, const std::vector<PlanStep>& steps) {
  std::ostringstream s;
  for (const PlanStep& st : steps)
    s << "(" << (st.op == Op::kPickUp ? "pickup" : "putdown") << " "
      << pddlName(p.scene().objects[st.object].name) << " "
      << pddlName(p.locations()[st.location].name) << " "
      << pddlName(p.graspName(st.object, st.grasp)) << ")\n";
  return s.str();
}

}  // namespace apprentice::task
