// Export of a grounded planning problem as PDDL (domain + problem), so that a standard PDDL
// planner or validator (e.g. VAL) can check our plans against the same predicates.
#pragma once
#include <string>
#include <vector>

#include "host/task/planner.h"

namespace apprentice::task {

/// The domain: types object/location/grasp, the predicates of Definition 2 and the two
/// operators of section 5.3 (ADL: quantified preconditions, universal effect). collision and
/// graspable carry the object too, because in free locations any object may stand.
std::string pddlDomain();
/// The problem: objects, locations, grasps, the init facts (objAtLoc, handEmpty, graspable,
/// collision, mustOccurBefore, locFor, hasGrasp) and the goal.
std::string pddlProblem(const PlanningProblem& problem, const std::string& name = "apprentice");
/// A plan in the usual PDDL plan-file form, one "(pickup box loc_box_s box_center)" a line.
std::string pddlPlan(const PlanningProblem& problem, const std::vector<PlanStep>& steps);
/// PDDL-safe lower-case identifier for a name.
std::string pddlName(const std::string& name);

}  // namespace apprentice::task
