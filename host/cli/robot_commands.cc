// Robot subcommands: sim, keygen, status, move, grip, pick, place, telemetry, demo. Without --link
// each starts its own simulated robot (apprentice-firmware) and stops it when done.
#include <unistd.h>

#include <chrono>
#include <condition_variable>
#include <mutex>
#include <optional>
#include <cmath>
#include <cstdio>
#include <memory>
#include <sstream>
#include <thread>

#include "host/cli/registry.h"
#include "host/cli/robot_connection.h"
#include "host/cli/report_output.h"
#include "common/error.h"
#include "common/files.h"
#include "common/link_key.h"
#include "host/link/glove_stream.h"
#include "host/link/link_client.h"
#include "host/link/sim_client.h"
#include "host/robot/camera_setup.h"
#include "host/robot/demo.h"
#include "host/robot/object_teaching.h"
#include "host/robot/sim_camera.h"
#include "host/robot/vision_pick_place.h"
#include "host/robot/vision_setup.h"
#include "host/robot/sim_process.h"
#include "proto/robot.pb.h"
#include "proto/robot_report.pb.h"

namespace apprentice::cli {
namespace {

using robot::SimProcess;

robot::PoseReport poseReport(const Eigen::Isometry3d& T) {
  robot::PoseReport o;
  o.set_x_m(T.translation().x());
  o.set_y_m(T.translation().y());
  o.set_z_m(T.translation().z());
  const Eigen::Quaterniond q(T.linear());
  for (double c : {q.w(), q.x(), q.y(), q.z()}) o.add_quaternion_wxyz(c);
  return o;
}

std::string motionName(link::MotionState m) {
  std::string n = link::MotionState_Name(m);
  return n.rfind("MOTION_", 0) == 0 ? n.substr(7) : n;
}

std::string faultNames(uint32_t bits) {
  std::string s;
  for (int c = 1; c < 32; ++c)
    if (bits & (1u << c)) s += (s.empty() ? "" : ",") + link::FaultCode_Name(static_cast<link::FaultCode>(c));
  return s.empty() ? "none" : s;
}

void addSim(CLI::App& root) {
  auto* c = root.add_subcommand("sim", "start the firmware in the simulator and print its link URL");
  auto link = std::make_shared<std::string>("tcp://127.0.0.1:0");
  auto sim = std::make_shared<std::string>("tcp://127.0.0.1:0");
  auto scene = std::make_shared<std::string>();
  auto speedup = std::make_shared<double>(1.0);
  c->add_option("--link", *link, "tcp://127.0.0.1:PORT (0 = free port) or serial:pty")->capture_default_str();
  c->add_option("--sim", *sim, "sim-only endpoint, tcp://HOST:PORT")->capture_default_str();
  c->add_option("--scene", *scene, "scene file (JSON Scene)");
  c->add_option("--speedup", *speedup, "sim time per wall time (0 = unpaced)")->capture_default_str();
  auto viewer = std::make_shared<bool>(false);
  c->add_flag("--viewer", *viewer, "show the live simulation in Simbody's visualizer (needs a display)");
  auto key = std::make_shared<std::string>();
  c->add_option("--key", *key, "pre-shared link key file (hex, mode 0600): authenticate the link; "
                               "required for a non-loopback --link");
  c->callback([=] {
    std::vector<std::string> args = {robot::firmwareExecutable(), "--link", *link, "--sim", *sim,
                                     "--speedup", std::to_string(*speedup)};
    if (!scene->empty()) {
      args.push_back("--scene");
      args.push_back(*scene);
    }
    if (*viewer) args.push_back("--viewer");
    if (!key->empty()) args.insert(args.end(), {"--key", *key});
    std::vector<char*> argv;
    for (auto& a : args) argv.push_back(a.data());
    argv.push_back(nullptr);
    execvp(argv[0], argv.data());
    throw Error("cannot run " + args[0] + ": " + std::strerror(errno));
  });
}

void addKeygen(CLI::App& root) {
  auto* c = root.add_subcommand("keygen", "write a new random pre-shared link key (32 bytes, hex, mode 0600)");
  auto out = std::make_shared<std::string>();
  c->add_option("--out", *out, "the key file to create (refused if it exists)")->required();
  c->callback([out] {
    writeNewLinkKeyFile(*out);
    std::printf("wrote a new link key to %s: give it to apprentice-firmware and the host as --key %s\n",
                out->c_str(), out->c_str());
  });
}

void addStatus(CLI::App& root) {
  auto* c = root.add_subcommand("status", "show the firmware's state, faults and link counters");
  auto con = std::make_shared<Connection>();
  con->addOptions(c, false);
  c->callback([con] {
    auto& l = con->open();
    const link::Status s = l.status();
    robot::StatusReport o;
    o.set_time_s(s.time_us() * 1e-6);
    o.set_motion(motionName(s.motion()));
    o.set_faults(faultNames(s.faults()));
    o.set_handshaken(s.handshaken());
    o.set_ticks(static_cast<double>(s.ticks()));
    o.set_control_overruns(s.control_overruns());
    *o.mutable_link() = s.link();
    const auto* d = link::LinkCounters::descriptor();
    const auto* r = s.link().GetReflection();
    std::ostringstream t;
    t << "url " << l.url() << "\nmotion " << motionName(s.motion()) << "\nfaults " << faultNames(s.faults())
      << "\nfirmware time " << s.time_us() * 1e-6 << " s, " << s.ticks() << " ticks, "
      << s.control_overruns() << " overruns\nlink";
    for (int i = 0; i < d->field_count(); ++i)
      t << " " << d->field(i)->name() << "=" << r->GetUInt32(s.link(), d->field(i));
    printReport(o, con->json, t.str());
  });
}

void addMove(CLI::App& root) {
  auto* c = root.add_subcommand("move", "move the arm: --joints q1,..,q6 (rad) or --pose x,y,z[,roll,pitch,yaw] (m, deg)");
  auto con = std::make_shared<Connection>();
  auto joints = std::make_shared<std::string>();
  auto pose = std::make_shared<std::string>();
  auto speed = std::make_shared<double>(0.0);
  con->addOptions(c, false);
  auto* j = c->add_option("--joints", *joints, "six joint angles, rad, comma-separated");
  auto* p = c->add_option("--pose", *pose, "tool position x,y,z (m) and optional roll,pitch,yaw (deg); "
                                           "default orientation: tool pointing down");
  j->excludes(p);
  c->add_option("--speed", *speed, "Cartesian speed m/s, or joint velocity scale (0, 1]; 0 = default");
  c->callback([=] {
    if (joints->empty() && pose->empty()) throw Error("move: give --joints or --pose");
    // Arguments are checked before any robot is started.
    std::vector<double> q, v;
    if (!joints->empty()) q = parseList(*joints, "--joints", 6, 6);
    else v = parseList(*pose, "--pose", 3, 6);
    if (!v.empty() && v.size() != 3 && v.size() != 6) throw Error("--pose: give x,y,z or x,y,z,roll,pitch,yaw");
    if (*speed < 0) throw Error("--speed must be >= 0");
    auto& l = con->open();
    robot::Robot r(l);
    robot::MoveOptions mo;
    if (!q.empty()) {
      mo.velocity_scale = *speed;
      r.moveJoints({q[0], q[1], q[2], q[3], q[4], q[5]}, mo);
    } else {
      Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
      T.translation() << v[0], v[1], v[2];
      T.linear() = robot::toolDown(Eigen::Vector3d::UnitX());
      if (v.size() == 6) {
        const double k = M_PI / 180.0;
        T.linear() = (Eigen::AngleAxisd(v[5] * k, Eigen::Vector3d::UnitZ()) *
                      Eigen::AngleAxisd(v[4] * k, Eigen::Vector3d::UnitY()) *
                      Eigen::AngleAxisd(v[3] * k, Eigen::Vector3d::UnitX())).toRotationMatrix();
      }
      mo.speed_m_s = *speed;
      r.moveTool(T, mo);
    }
    const link::Telemetry t = r.telemetry();
    robot::MoveReport o;
    for (float q : t.position_rad()) o.add_joints_rad(q);
    *o.mutable_tool() = poseReport(robot::toIsometry(t.tool()));
    std::ostringstream s;
    s << "reached: tool at (" << t.tool().x_m() << ", " << t.tool().y_m() << ", " << t.tool().z_m() << ") m";
    printReport(o, con->json, s.str());
  });
}

void addGrip(CLI::App& root) {
  auto* c = root.add_subcommand("grip", "gripper: open, close (to force) or --width W");
  auto con = std::make_shared<Connection>();
  auto action = std::make_shared<std::string>();
  auto width = std::make_shared<double>(-1.0);
  auto force = std::make_shared<double>(40.0);
  con->addOptions(c, false);
  c->add_option("action", *action, "open | close")->check(CLI::IsMember({"open", "close"}));
  c->add_option("--width", *width, "move the jaws to this opening (m)");
  c->add_option("--force", *force, "grip force when closing (N)")->capture_default_str();
  c->callback([=] {
    if (action->empty() && *width < 0) throw Error("grip: give open, close or --width W");
    if (!(*force > 0 && *force <= 100)) throw Error("--force must be in (0, 100] N");
    auto& l = con->open();
    robot::Robot r(l);
    if (*action == "open") r.openGripper();
    else if (*action == "close") r.closeGripper(*force);
    else r.gripperWidth(*width);
    const link::Telemetry t = r.telemetry();
    robot::GripReport o;
    o.set_width_m(t.gripper().width_m());
    o.set_force_n(t.gripper().force_n());
    o.set_contact(t.gripper().contact());
    std::ostringstream s;
    s << "gripper width " << t.gripper().width_m() << " m, force " << t.gripper().force_n() << " N, "
      << (t.gripper().contact() ? "holding" : "no contact");
    printReport(o, con->json, s.str());
  });
}

robot::TablePose parseTarget(double x, double y, double theta_deg) {
  if (!std::isfinite(x) || !std::isfinite(y) || !std::isfinite(theta_deg))
    throw Error("target pose must be finite");
  return {x, y, theta_deg * M_PI / 180.0};
}

robot::PlaceReport placeReport(const robot::PlaceResult& r, const std::string& object, const robot::TablePose& t) {
  robot::PlaceReport o;
  o.set_success(r.success);
  o.set_object(object);
  o.set_position_error_m(r.position_error_m);
  o.set_orientation_error_deg(r.orientation_error_deg);
  for (double x : {t.x_m, t.y_m, t.theta_rad * 180.0 / M_PI}) o.add_target(x);
  for (double x : {r.final_position_m.x(), r.final_position_m.y(), r.final_position_m.z(), r.final_theta_deg})
    o.add_final(x);
  o.set_sim_time_s(r.sim_time_s);
  return o;
}

std::string placeText(const robot::PlaceResult& r, const std::string& object) {
  char buf[256];
  std::snprintf(buf, sizeof(buf), "%s: %s placed %.1f mm and %.2f deg from its target (%.1f s of robot time)",
                r.success ? "success" : "FAILED", object.c_str(), r.position_error_m * 1000,
                r.orientation_error_deg, r.sim_time_s);
  return buf;
}

using robot::revealGroundTruth;

/// A pick and place with the robot's own eyes (the demo, and place with vision): calibrate the
/// scene camera and learn the scene's objects (or read them from files), then find the
/// object, pick, place and check it by camera; ground truth only to score.
robot::PlaceReport visionPlace(link::LinkClient& l, link::SimClient& sim, const sim::Scene& scene,
                               const std::string& object, const robot::TablePose& target,
                               const robot::VisionSetupSources& sources, const WristRefineOptions& wrist,
                               std::string& text) {
  const sim::SceneObject& obj = robot::findObject(scene, object);
  const double table_z = scene.has_table() ? scene.table().center_m().z() : 0.0;
  const uint64_t t0 = sim.getTime_us();
  const robot::VisionSetup setup = robot::setUpVision(sim, scene, sources);
  robot::requireModels(setup, {object});
  robot::SimCamera camera(sim, "scene"), wrist_camera(sim, "wrist");
  robot::VisionPickPlaceOptions options;
  if (wrist.refine) {
    options.wrist = robot::WristCamera{};
    options.wrist->camera = &wrist_camera;
    options.wrist->calibration = robot::setUpWristCamera(l, sim, scene, wrist.calibration_path);
  }
  const robot::VisionPickPlaceResult v =
      robot::pickAndPlaceWithVision(l, camera, setup.calibration, setup.models, obj, target, table_z, options);
  const uint64_t t1 = sim.getTime_us();
  // The run is over: only now is the simulator asked where things really are.
  revealGroundTruth(sim);
  robot::PlaceResult r = robot::measurePlacement(obj, robot::toIsometry(sim.getPose(object)), target, table_z);
  r.sim_time_s = (t1 - t0) * 1e-6;
  robot::PlaceReport o = placeReport(r, object, target);
  o.set_perception("vision");
  // Where the object stood when the robot looked: the scene's start pose.
  const robot::TablePose start{obj.pose().position_m().x(), obj.pose().position_m().y(),
                               robot::yawOf(robot::toIsometry(obj.pose()))};
  auto position_error = [&](double x, double y) { return std::hypot(x - start.x_m, y - start.y_m); };
  auto heading_error = [&](double theta_rad) { return robot::headingError_deg(obj, theta_rad, start.theta_rad); };
  const bool wrist_took = v.wrist_seen && v.wrist_used > 0;
  const double pick_x = wrist_took ? v.perceived_wrist.x_m : v.perceived_pick.x_m;
  const double pick_y = wrist_took ? v.perceived_wrist.y_m : v.perceived_pick.y_m;
  const double pick_theta = wrist_took ? v.perceived_wrist.theta_deg * M_PI / 180 : v.perceived_pick.theta_rad;
  o.set_perceived_error_m(position_error(pick_x, pick_y));
  o.set_perceived_heading_error_deg(heading_error(pick_theta));
  o.set_wrist_refine(wrist.refine);
  if (wrist.refine) {
    o.set_scene_perceived_error_m(position_error(v.perceived_pick.x_m, v.perceived_pick.y_m));
    o.set_scene_perceived_heading_error_deg(heading_error(v.perceived_pick.theta_rad));
    if (v.wrist_seen) {
      o.set_wrist_perceived_error_m(position_error(v.perceived_wrist.x_m, v.perceived_wrist.y_m));
      o.set_wrist_perceived_heading_error_deg(heading_error(v.perceived_wrist.theta_deg * M_PI / 180));
    }
    o.set_wrist_used(uint32_t(v.wrist_used));
  }
  o.set_attempts(uint32_t(v.attempts));
  for (double a : {v.perceived_final.x_m, v.perceived_final.y_m, v.perceived_final.theta_rad * 180 / M_PI})
    o.add_perceived_final(a);
  char line[300];
  std::snprintf(line, sizeof(line), " (vision: seen %.1f mm from where it stood, %d pick(s))",
                o.perceived_error_m() * 1000, v.attempts);
  text = placeText(r, object) + line;
  if (wrist.refine) {
    char seen[64] = "did not see it";
    if (v.wrist_seen) std::snprintf(seen, sizeof(seen), "%.2f mm", o.wrist_perceived_error_m() * 1000);
    std::snprintf(line, sizeof(line), "\nscene camera %.2f mm, %.2f deg; wrist camera %s; %d pick(s) took its pose",
                  o.scene_perceived_error_m() * 1000, o.scene_perceived_heading_error_deg(), seen, v.wrist_used);
    text += line;
  }
  return o;
}

void addPickPlace(CLI::App& root) {
  auto* c = root.add_subcommand("pick", "pick a named object from the table, found by the scene camera "
                                        "(or its ground-truth pose), and hold it");
  auto con = std::make_shared<Connection>();
  auto object = std::make_shared<std::string>();
  auto pick_perception = std::make_shared<PerceptionOptions>();
  auto pick_wrist = std::make_shared<WristRefineOptions>();
  con->addOptions(c);
  c->add_option("--object", *object, "object name in the scene")->required();
  pick_perception->addOptions(c);
  pick_wrist->addOptions(c);
  c->callback([=] {
    const bool vision = pick_perception->check(con->link_url) == robot::Perception::kVision;
    pick_wrist->check(vision);
    con->no_ground_truth = vision;
    auto& l = con->open();
    auto sim = con->sim();
    const sim::Scene scene = con->scene();
    const sim::SceneObject& obj = robot::findObject(scene, *object);
    if (con->process) sim.loadScene(scene);
    robot::Robot r(l);
    robot::PickPlace pp(r);
    std::string seen_text;
    if (vision) {
      const robot::VisionSetup setup = robot::setUpVision(sim, scene, pick_perception->sources);
      robot::requireModels(setup, {*object});
      robot::SimCamera wrist_camera(sim, "wrist");
      robot::WristCamera wrist;
      wrist.camera = &wrist_camera;
      if (pick_wrist->refine) wrist.calibration = robot::setUpWristCamera(l, sim, scene, pick_wrist->calibration_path);
      r.moveJoints(robot::cameraClearJoints());
      robot::SimCamera camera(sim, "scene");
      std::optional<vision::PerceivedObject> seen;
      for (const vision::PerceivedObject& p : robot::perceiveTable(camera, setup.calibration, setup.models))
        if (p.name == *object) seen = p;
      if (!seen) throw Error("the scene camera does not see '" + *object + "' on the table");
      r.moveJoints(robot::homeJoints());
      const double table_z = scene.has_table() ? scene.table().center_m().z() : 0.0;
      robot::TablePose at{seen->x_m, seen->y_m, seen->theta_deg * M_PI / 180};
      if (pick_wrist->refine) {
        const robot::WristLook w =
            robot::lookWithWristCamera(l, wrist, setup.models, *object, at, table_z + obj.size_m().z());
        if (w.used) at = {w.object.x_m, w.object.y_m, w.object.theta_deg * M_PI / 180};
      }
      pp.pick(obj, robot::standingPose(at, table_z, obj.size_m().z()));
      // Picked: only now is the simulator asked where the object really is.
      revealGroundTruth(sim);
      char line[160];
      std::snprintf(line, sizeof(line), " (seen by the scene camera at %.4f, %.4f m, %.1f deg)", seen->x_m, seen->y_m,
                    seen->theta_deg);
      seen_text = line;
    } else {
      pp.pick(obj, robot::toIsometry(sim.getPose(*object)));
    }
    const auto p = robot::toIsometry(sim.getPose(*object));
    robot::PickReport o;
    o.set_object(*object);
    o.set_held(r.telemetry().gripper().contact());
    *o.mutable_pose() = poseReport(p);
    o.set_perception(vision ? "vision" : "ground-truth");
    printReport(o, con->json, (o.held() ? "holding " : "not holding ") + *object + seen_text);
    if (!o.held()) throw Error("the gripper holds nothing");
  });

  auto* pl = root.add_subcommand("place", "pick a named object and place it at --x --y --theta-deg: found and "
                                          "checked by the scene camera (or ground truth), scored after");
  auto con2 = std::make_shared<Connection>();
  auto obj2 = std::make_shared<std::string>();
  auto x = std::make_shared<double>(NAN), y = std::make_shared<double>(NAN), th = std::make_shared<double>(0.0);
  auto place_perception = std::make_shared<PerceptionOptions>();
  auto place_wrist = std::make_shared<WristRefineOptions>();
  con2->addOptions(pl);
  pl->add_option("--object", *obj2, "object name in the scene")->required();
  pl->add_option("--x", *x, "target x of the object's centre (m, base frame)")->required();
  pl->add_option("--y", *y, "target y (m)")->required();
  pl->add_option("--theta-deg", *th, "target yaw about the vertical (deg)");
  place_perception->addOptions(pl);
  place_wrist->addOptions(pl);
  pl->callback([=] {
    const auto target = parseTarget(*x, *y, *th);
    const bool vision = place_perception->check(con2->link_url) == robot::Perception::kVision;
    place_wrist->check(vision);
    con2->no_ground_truth = vision;
    auto& l = con2->open();
    auto sim = con2->sim();
    const sim::Scene scene = con2->scene();
    robot::findObject(scene, *obj2);
    if (con2->process) sim.loadScene(scene);
    robot::PlaceReport o;
    std::string text;
    if (vision) {
      o = visionPlace(l, sim, scene, *obj2, target, place_perception->sources, *place_wrist, text);
    } else {
      const auto r = robot::pickAndPlace(l, sim, scene, *obj2, target);
      o = placeReport(r, *obj2, target);
      o.set_perception("ground-truth");
      text = placeText(r, *obj2);
    }
    printReport(o, con2->json, text);
    if (!o.success()) throw Error("placement outside tolerance");
  });
}

void addTelemetry(CLI::App& root) {
  auto* c = root.add_subcommand("telemetry", "stream telemetry as lines, or record it to a file");
  auto con = std::make_shared<Connection>();
  auto duration = std::make_shared<double>(1.0);
  auto rate = std::make_shared<unsigned>(100);
  auto out = std::make_shared<std::string>();
  auto glove = std::make_shared<bool>(false);
  con->addOptions(c, false);
  c->add_option("--duration", *duration, "seconds of firmware time to stream")->capture_default_str();
  c->add_option("--rate", *rate, "telemetry rate in Hz (a divisor of 1000)")->capture_default_str();
  c->add_option("--out", *out, "record to this file (binary apprentice.robot.TelemetryLog)");
  c->add_flag("--glove", *glove, "also stream the glove's samples");
  c->callback([=] {
    if (!(*duration > 0)) throw Error("--duration must be > 0");
    if (*rate == 0 || *rate > 1000 || 1000 % *rate != 0) throw Error("--rate must divide 1000");
    auto& l = con->open();
    robot::TelemetryLog log;
    l.startRecording();
    std::unique_ptr<link::GloveStream> glove_stream;
    if (*glove) {
      glove_stream = std::make_unique<link::GloveStream>(l, *rate);
    } else {
      link::Envelope cfg;
      cfg.mutable_telemetry_config()->set_telemetry_hz(*rate);
      const auto ack = l.command(cfg);
      if (ack.result() != link::RESULT_OK) throw Error("telemetry configuration refused: " + ack.detail());
    }
    const uint64_t t0 = l.waitTelemetry([](const link::Telemetry&) { return true; }, 10.0).time_us();
    const uint64_t t_end = t0 + static_cast<uint64_t>(*duration * 1e6);
    l.waitTelemetry([t_end](const link::Telemetry& t) { return t.time_us() >= t_end; },
                    *duration * 20 + 10, "telemetry until the end time");
    auto samples = l.stopRecording();
    if (glove_stream)
      for (link::GloveSample& g : glove_stream->take()) *log.add_glove() = std::move(g);
    glove_stream.reset();
    uint64_t first = 0, last = 0;
    for (const auto& t : samples) {
      if (t.time_us() < t0 || t.time_us() > t_end) continue;
      if (!first) first = t.time_us();
      last = t.time_us();
      *log.add_telemetry() = t;
    }
    const auto counters = l.counters();
    if (!out->empty()) writeProtoFile(*out, log);
    robot::TelemetryReport o;
    o.set_samples(static_cast<uint32_t>(log.telemetry_size()));
    o.set_glove_samples(static_cast<uint32_t>(log.glove_size()));
    o.set_span_s((last - first) * 1e-6);
    o.set_seq_gaps(static_cast<uint32_t>(counters.seq_gaps));
    std::ostringstream s;
    if (out->empty()) {
      for (const auto& t : log.telemetry()) {
        s << t.time_us() * 1e-6 << " " << motionName(t.motion());
        for (float q : t.position_rad()) s << " " << q;
        s << " tool " << t.tool().x_m() << " " << t.tool().y_m() << " " << t.tool().z_m() << " grip "
          << t.gripper().width_m() << "\n";
      }
    }
    s << log.telemetry_size() << " telemetry samples over " << (last - first) * 1e-6 << " s, "
      << counters.seq_gaps << " lost" << (out->empty() ? "" : ", written to " + *out);
    printReport(o, con->json, s.str());
  });
}

void addDemo(CLI::App& root) {
  auto* c = root.add_subcommand("demo", "find the box with the scene camera, pick it, place it at a target pose "
                                        "and check it by camera; scored against the simulator's ground truth after");
  auto con = std::make_shared<Connection>();
  auto object = std::make_shared<std::string>("box");
  auto x = std::make_shared<double>(-0.40), y = std::make_shared<double>(0.10), th = std::make_shared<double>(30.0);
  auto perception = std::make_shared<std::string>("vision");
  auto wrist = std::make_shared<WristRefineOptions>();
  con->addOptions(c);
  c->add_option("--object", *object, "object to move")->capture_default_str();
  c->add_option("--x", *x, "target x (m)")->capture_default_str();
  c->add_option("--y", *y, "target y (m)")->capture_default_str();
  c->add_option("--theta-deg", *th, "target yaw (deg)")->capture_default_str();
  c->add_option("--perception", *perception,
                "vision: the scene camera (the simulator started here refuses ground truth until the end); "
                "ground-truth: the simulator's object poses")
      ->check(CLI::IsMember({"vision", "ground-truth"}))
      ->capture_default_str();
  wrist->addOptions(c);
  c->callback([=] {
    const auto target = parseTarget(*x, *y, *th);
    const bool vision = *perception == "vision";
    wrist->check(vision);
    con->no_ground_truth = vision;
    auto& l = con->open();
    auto sim = con->sim();
    const sim::Scene scene = con->scene();
    sim.loadScene(scene);
    const auto t0 = std::chrono::steady_clock::now();
    robot::PlaceReport o;
    std::string text;
    if (vision) {
      o = visionPlace(l, sim, scene, *object, target, {}, *wrist, text);
    } else {
      const auto r = robot::pickAndPlace(l, sim, scene, *object, target);
      o = placeReport(r, *object, target);
      o.set_perception("ground-truth");
      text = placeText(r, *object);
    }
    o.set_wall_time_s(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
    printReport(o, con->json, text);
    if (!o.success()) throw Error("placement outside tolerance (1 cm, 5 deg)");
  });
}

void addSafety(CLI::App& root) {
  struct Simple {
    const char* name;
    const char* help;
    void (*fill)(link::Envelope&);
  };
  static const Simple kCommands[] = {
      {"stop", "controlled stop of the current motion", [](link::Envelope& e) { e.mutable_stop(); }},
      {"estop", "emergency stop: hold where the arm is; latched until reset",
       [](link::Envelope& e) { e.mutable_estop(); }},
      {"reset", "clear latched faults and e-stop", [](link::Envelope& e) { e.mutable_reset(); }},
  };
  for (const Simple& k : kCommands) {
    auto* c = root.add_subcommand(k.name, k.help);
    auto con = std::make_shared<Connection>();
    con->addOptions(c, false);
    auto fill = k.fill;
    std::string name = k.name;
    c->callback([con, fill, name] {
      auto& l = con->open();
      link::Envelope env;
      fill(env);
      const link::CommandAck a = l.command(env);
      robot::CommandReport o;
      o.set_result(robot::resultName(a.result()));
      o.set_detail(a.detail());
      printReport(o, con->json, name + ": " + robot::resultName(a.result()) +
                                          (a.detail().empty() ? "" : " (" + a.detail() + ")"));
      if (a.result() != link::RESULT_OK) throw Error(name + " refused");
    });
  }

  auto* p = root.add_subcommand("param", "read or set a firmware parameter (NAME [VALUE])");
  auto con = std::make_shared<Connection>();
  auto name = std::make_shared<std::string>();
  auto value = std::make_shared<double>(NAN);
  auto persist = std::make_shared<bool>(false);
  con->addOptions(p, false);
  p->add_option("name", *name, "parameter name, e.g. watchdog_ms")->required();
  p->add_option("value", *value, "new value (omit to read)");
  p->add_flag("--persist", *persist, "also write it to the firmware's non-volatile store");
  p->callback([=] {
    if (name->empty() || name->size() > 23) throw Error("param: name must be 1 to 23 characters");
    auto& l = con->open();
    if (!std::isnan(*value)) {
      link::Envelope env;
      env.mutable_set_param()->set_name(*name);
      env.mutable_set_param()->set_value(static_cast<float>(*value));
      env.mutable_set_param()->set_persist(*persist);
      const auto a = l.command(env);
      if (a.result() != link::RESULT_OK)
        throw Error("param " + *name + ": " + robot::resultName(a.result()) + " (" + a.detail() + ")");
    }
    std::optional<link::ParamValue> got;
    std::mutex mu;
    std::condition_variable cv;
    const int id = l.subscribe([&](const link::Envelope& e) {
      if (!e.has_param_value()) return;
      std::lock_guard<std::mutex> g(mu);
      got = e.param_value();
      cv.notify_all();
    });
    link::Envelope q;
    q.mutable_get_param()->set_name(*name);
    l.send(q);
    std::unique_lock<std::mutex> lk(mu);
    const bool ok = cv.wait_for(lk, std::chrono::seconds(3), [&] { return got.has_value(); });
    lk.unlock();
    l.unsubscribe(id);
    if (!ok) throw Error("param " + *name + ": no answer from the firmware");
    if (!got->found()) throw Error("param: the firmware has no parameter '" + *name + "'");
    robot::ParamReport o;
    o.set_name(got->name());
    o.set_value(got->value());
    std::ostringstream t;
    t << got->name() << " = " << got->value();
    printReport(o, con->json, t.str());
  });
}

CommandRegistrar reg([](CLI::App& root) {
  addSim(root);
  addKeygen(root);
  addSafety(root);
  addStatus(root);
  addMove(root);
  addGrip(root);
  addPickPlace(root);
  addTelemetry(root);
  addDemo(root);
});

}  // namespace
}  // namespace apprentice::cli
