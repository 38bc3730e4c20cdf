// The fixture against simulated operators fixed in advance (docs/operator.md, "The operator
// family"): each operator demonstrates every path of the family, a model per path and seed is
// trained on those demonstrations, and the operator teleoperates the path again with and
// without it. The family and its two paths were written down before they were measured, and
// neither the family nor the paths were used while developing the fixture.
#pragma once
#include <string>
#include <vector>

#include "host/fixture_robot/fixture_evaluation.h"
#include "proto/fixture_report.pb.h"
#include "proto/sim.pb.h"

namespace apprentice::fixture_robot {

/// One simulated operator: a name and its options (absent fields: the defaults).
struct OperatorMember {
  std::string name;
  sim::OperatorOptions options;
};

/// The family, in report order.
std::vector<OperatorMember> operatorFamily();

/// Its two paths, four line directions each: `family_a` (-x, +z, +y, -z) and `family_b`
/// (diagonal in the table plane, +z, -y, -x).
std::vector<fixture::Scenario> familyPaths();

/// The operators row of an evaluation: means over its experiments without a detour (with
/// against without the fixture), the models' states, and one entry per experiment.
fixture::FixtureOperatorRow operatorRow(const std::string& name, const sim::OperatorOptions& options,
                                        const Evaluation& evaluation);

/// Every member of the family on every path of the family: `base` gives seeds, demos,
/// workers and the robot; its experiments and operator are replaced. The report holds the
/// operators rows only.
fixture::FixtureEvalReport evaluateOperatorFamily(const EvaluationOptions& base);

}  // namespace apprentice::fixture_robot
