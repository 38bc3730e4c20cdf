// Teaching objects through the camera and perceiving them: teach objects, perceive. Both need
// the scene camera's calibration (--calibration, from camera calibrate); a simulated robot
// started here is calibrated first when none is given.
#include <cstdio>
#include <filesystem>
#include <memory>
#include <sstream>
#include <string>

#include "common/error.h"
#include "host/cli/registry.h"
#include "host/cli/report_output.h"
#include "host/cli/robot_connection.h"
#include "host/robot/camera_setup.h"
#include "host/robot/object_teaching.h"
#include "host/robot/sim_camera.h"
#include "host/vision/camera_calibration.h"
#include "host/vision/table_object.h"
#include "proto/robot_report.pb.h"

namespace apprentice::cli {
namespace {

/// The command's scene with the arm out of the camera's view when it does not say where it is.
sim::Scene cameraScene(const Connection& con) { return robot::withArmOutOfView(con.scene()); }

void addTeachObjects(CLI::App* teach) {
  auto* c = teach->add_subcommand("objects",
                                  "learn the scene's objects with the scene camera: each stood alone where the scene "
                                  "puts it, learned by image differencing into RFCH and SIFT models");
  auto con = std::make_shared<Connection>();
  auto out = std::make_shared<std::string>();
  auto calibration = std::make_shared<std::string>();
  con->addOptions(c);
  c->add_option("--out", *out, "folder for the models (NAME.table.pb each)")->required();
  c->add_option("--calibration", *calibration, "the scene camera's calibration (camera calibrate)");
  c->callback([=] {
    const sim::Scene scene = cameraScene(*con);
    if (scene.objects_size() == 0) throw Error("teach objects: the scene has no objects");
    con->startSimulatorIfNeeded();
    link::SimClient sim = con->sim("the simulator's camera and scenes");
    const vision::CalibratedCamera cal = con->calibration(sim, *calibration, con->scene());
    const robot::TaughtObjects taught = robot::teachSceneObjects(sim, scene, cal);
    if (taught.learned.empty()) throw Error("teach objects: no object could be learned (" +
                                            taught.not_learned.front().second + ")");
    std::filesystem::create_directories(*out);
    robot::TeachObjectsReport r;
    r.set_out(*out);
    std::ostringstream t;
    for (const auto& [name, why] : taught.not_learned) {
      robot::NotTaughtObject* n = r.add_not_learned();
      n->set_name(name);
      n->set_reason(why);
      t << name << ": not learned: " << why << "\n";
    }
    for (const vision::TableObject& o : taught.learned) {
      vision::saveTableObject((std::filesystem::path(*out) / vision::tableObjectFileName(o.name)).string(), o);
      robot::TaughtObject* a = r.add_objects();
      a->set_name(o.name);
      a->set_views(uint32_t(o.views.size()));
      uint32_t n = 0;
      for (const auto& v : o.views) n += uint32_t(v.keypoints.size());
      a->set_features(n);
      t << o.name << ": " << o.views.size() << " view(s), " << n << " features\n";
    }
    t << "wrote " << taught.learned.size() << " model(s) to " << *out;
    printReport(r, con->json, t.str());
  });
}

void addPerceive(CLI::App& root) {
  auto* c = root.add_subcommand("perceive", "find the taught objects on the table with the scene camera: "
                                            "x, y (m, base frame) and heading");
  auto con = std::make_shared<Connection>();
  auto models = std::make_shared<std::string>("models");
  auto calibration = std::make_shared<std::string>();
  con->addOptions(c);
  c->add_option("--models", *models, "folder of object models (teach objects)")->capture_default_str();
  c->add_option("--calibration", *calibration, "the scene camera's calibration (camera calibrate)");
  c->callback([=] {
    const std::vector<vision::TableObject> objects = vision::loadTableObjects(*models);
    con->startSimulatorIfNeeded();
    link::SimClient sim = con->sim("the simulator's camera");
    const vision::CalibratedCamera cal = con->calibration(sim, *calibration, con->scene());
    if (con->process) sim.loadScene(cameraScene(*con));
    robot::SimCamera camera(sim, "scene");
    robot::PerceiveReport r;
    std::ostringstream t;
    for (const vision::PerceivedObject& p : robot::perceiveTable(camera, cal, objects)) {
      robot::PerceivedObjectReport* o = r.add_objects();
      o->set_name(p.name);
      o->set_x(p.x_m);
      o->set_y(p.y_m);
      o->set_theta_deg(p.theta_deg);
      o->set_score(p.score);
      o->set_inliers(uint32_t(p.inliers));
      char line[160];
      std::snprintf(line, sizeof(line), "%s at (%.4f, %.4f) m, %.1f deg (%d features)\n", p.name.c_str(), p.x_m,
                    p.y_m, p.theta_deg, p.inliers);
      t << line;
    }
    if (r.objects_size() == 0) t << "no taught object in view\n";
    std::string text = t.str();
    text.pop_back();
    printReport(r, con->json, text);
  });
}

static CommandRegistrar reg([](CLI::App& root) {
  auto* teach = subcommandGroup(root, "teach", kTeachHelp);
  addTeachObjects(teach);
  addPerceive(root);
});

}  // namespace
}  // namespace apprentice::cli
