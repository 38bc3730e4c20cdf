// `apprentice grasp quality`: epsilon-L1 and volume-L1 (thesis 4.4.4.1) of a grasp given as
// its contacts on an object, read from a JSON file (host/grasp/grasp_quality.h).
#include <cmath>
#include <memory>
#include <sstream>
#include <string>

#include <CLI/CLI.hpp>

#include "common/error.h"
#include "host/cli/registry.h"
#include "host/cli/report_output.h"
#include "host/grasp/grasp_quality.h"
#include "proto/grasp_report.pb.h"

namespace apprentice::cli {
namespace {

using namespace apprentice::grasp;

struct QualityArgs {
  std::string contacts;
  FrictionCone cone;
  bool json = false;
};

std::string qualityText(const GraspQualityReport& r) {
  std::ostringstream t;
  t.precision(4);
  if (r.force_closure())
    t << "force closure: epsilon-L1 " << r.epsilon() << ", volume-L1 " << r.volume();
  else
    t << "not force closure (the wrench space spans " << r.wrench_space_dimension()
      << " of 6 dimensions" << (r.wrench_space_dimension() == 6 ? " but misses the origin" : "")
      << "): epsilon-L1 0, volume-L1 " << r.volume();
  t << " (" << r.contacts() << (r.contacts() == 1 ? " contact" : " contacts") << ", mu " << r.mu()
    << ", " << r.edges() << " edges per cone)";
  return t.str();
}

void runQuality(const QualityArgs& a) {
  // The options first, so a bad one is named as the user typed it.
  if (!std::isfinite(a.cone.friction_coefficient) || a.cone.friction_coefficient < 0) {
    std::ostringstream s;
    s << "--mu must be a finite friction coefficient >= 0, got " << a.cone.friction_coefficient;
    throw Error(s.str());
  }
  if (a.cone.edges < 3)
    throw Error("--edges must be at least 3 (edges per friction cone), got " + std::to_string(a.cone.edges));
  const GraspContacts grasp = readGraspContacts(a.contacts);
  const GraspQuality q = graspQuality(grasp, a.cone);
  GraspQualityReport r;
  r.set_force_closure(q.force_closure);
  r.set_epsilon(q.epsilon_l1);
  r.set_volume(q.volume_l1);
  r.set_contacts(static_cast<uint32_t>(grasp.contacts.size()));
  r.set_mu(a.cone.friction_coefficient);
  r.set_edges(static_cast<uint32_t>(a.cone.edges));
  r.set_wrench_space_dimension(static_cast<uint32_t>(q.wrench_space_dimension));
  printReport(r, a.json, qualityText(r));
}

CommandRegistrar reg([](CLI::App& root) {
  CLI::App* grasp_cmd = subcommandGroup(root, "grasp", kGraspHelp);
  auto a = std::make_shared<QualityArgs>();
  auto* quality = grasp_cmd->add_subcommand(
      "quality", "epsilon-L1 and volume-L1 of a grasp's point contacts with friction (thesis 4.4.4.1)");
  quality->add_option("--contacts", a->contacts,
                      "contacts file: {\"torque_radius_m\": r, \"contacts\": [{\"position_m\": [x, y, z], "
                      "\"normal\": [nx, ny, nz]}, ...]} with normals into the object, optional "
                      "\"center_m\": [x, y, z] (default the origin)")
      ->required();
  quality->add_option("--mu", a->cone.friction_coefficient, "Coulomb friction coefficient")
      ->capture_default_str();
  quality->add_option("--edges", a->cone.edges, "edges of each linearized friction cone")
      ->capture_default_str();
  quality->add_flag("--json", a->json, "print JSON");
  quality->callback([a] { runQuality(*a); });
});

}  // namespace
}  // namespace apprentice::cli
