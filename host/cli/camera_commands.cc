// Camera subcommands: snap (one frame to a file). The simulated robot's cameras are read over
// its sim endpoint; --source reads a real camera or a video through OpenCV instead.
#include <cstdio>
#include <memory>
#include <string>

#include "common/error.h"
#include "host/cli/registry.h"
#include "host/cli/report_output.h"
#include "host/cli/robot_connection.h"
#include "host/robot/demo.h"
#include "host/robot/sim_camera.h"
#include "host/vision/camera.h"
#include "host/vision/image_io.h"
#include "proto/robot_report.pb.h"

namespace apprentice::cli {
namespace {

void addSnap(CLI::App* camera) {
  auto* c = camera->add_subcommand("snap", "take one frame from a camera and write it to an image file");
  auto con = std::make_shared<Connection>();
  auto out = std::make_shared<std::string>();
  auto name = std::make_shared<std::string>("scene");
  auto source = std::make_shared<std::string>();
  con->addOptions(c);
  c->add_option("--out", *out, "image file to write (.png, .jpg, ...)")->required();
  auto* cam = c->add_option("--camera", *name, "the simulated robot's camera: scene | wrist")->capture_default_str();
  auto* src = c->add_option("--source", *source,
                            "read a real camera or a video through OpenCV instead: a device index (0), a "
                            "video file or an image pattern");
  src->excludes(cam);
  c->callback([=] {
    robot::SnapReport r;
    cv::Mat frame;
    if (!source->empty()) {
      vision::OpenCvCamera device(*source);
      if (!device.grab(frame)) throw Error("camera " + *source + ": no frame (end of the stream)");
      r.set_camera(*source);
    } else {
      con->startSimulatorIfNeeded();
      link::SimClient sim = con->sim("the simulator's cameras");
      if (con->process && con->scene_path.empty()) sim.loadScene(robot::demoScene());
      robot::SimCamera camera(sim, *name);
      camera.grab(frame);
      r.set_camera(*name);
      r.set_time_s(camera.lastTime_us() * 1e-6);
    }
    vision::writeImage(*out, frame);
    r.set_out(*out);
    r.set_width(uint32_t(frame.cols));
    r.set_height(uint32_t(frame.rows));
    printReport(r, con->json,
                "wrote " + *out + " (" + std::to_string(frame.cols) + " x " + std::to_string(frame.rows) + ", " +
                    r.camera() + ")");
  });
}

static CommandRegistrar reg([](CLI::App& root) {
  auto* camera = subcommandGroup(root, "camera", "the robot's cameras: snap, calibrate");
  addSnap(camera);
});

}  // namespace
}  // namespace apprentice::cli
