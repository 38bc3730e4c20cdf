// Teaching by demonstration from the command line (thesis 5.2-5.5): teach record (the
// simulated person shows, the robot watches: glove and scene camera), teach learn (a task from
// several recorded demonstrations), teach show (its states, sequences and constraints), teach
// eval (the experiment of 5.5.4.2) and teach imitate (a goal image as the demonstration).
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "common/error.h"
#include "common/files.h"
#include "host/cli/registry.h"
#include "host/cli/report_output.h"
#include "host/cli/robot_connection.h"
#include "host/cli/synthetic_sources.h"
#include "host/robot/camera_setup.h"
#include "host/robot/vision_setup.h"
#include "host/task/geometry.h"
#include "host/task/task_model.h"
#include "host/task_robot/scene_mapping.h"
#include "host/task_robot/vision_run.h"
#include "host/teaching/demonstration_recording.h"
#include "host/teaching/teaching_experiment.h"
#include "host/teaching/teaching_script.h"
#include "host/vision/image_io.h"
#include "host/vision/table_object.h"
#include "proto/task.pb.h"
#include "proto/teaching.pb.h"

namespace apprentice::cli {

namespace {

namespace fs = std::filesystem;

struct RecordArgs {
  std::string script, out, calibration, models, grasp_model;
  teaching::RecordOptions options;
  double white_glove_noise_m = -1;
  Connection con;
};

std::string recordText(const teaching::RecordingReport& r) {
  std::ostringstream t;
  char line[256];
  t << "seen before the demonstration:";
  for (const auto& m : r.initial()) {
    std::snprintf(line, sizeof(line), " %s (%.3f, %.3f, %.1f deg)", m.object().c_str(), m.x(), m.y(), m.theta_deg());
    t << line;
  }
  t << "\n";
  for (int i = 0; i < r.handlings_size(); ++i) {
    const auto& h = r.handlings(i);
    std::snprintf(line, sizeof(line), "handling %d: closed %.2f s, released %.2f s, grasp %s: ", i + 1,
                  h.grasp_closed_s(), h.released_s(), h.grasp().empty() ? "?" : h.grasp().c_str());
    t << line;
    if (h.object().empty()) {
      t << "nothing seen moved\n";
    } else {
      std::snprintf(line, sizeof(line), "%s to (%.3f, %.3f) m, %.1f deg (moved %.0f mm, seen in %s)\n",
                    h.object().c_str(), h.x(), h.y(), h.theta_deg(), h.moved_m() * 1000, h.frame().c_str());
      t << line;
    }
  }
  for (const auto& w : r.warnings()) t << "warning: " << w << "\n";
  t << r.glove_samples() << " glove samples, " << r.frames_grabbed() << " frames over "
    << r.duration_s() << " s; written to " << r.out();
  return t.str();
}

void addRecord(CLI::App* teach) {
  auto* c = teach->add_subcommand("record", "the simulated person performs a script while the robot watches "
                                            "(glove and scene camera, no ground truth); writes what it observed");
  auto a = std::make_shared<RecordArgs>();
  c->add_option("--script", a->script, "{\"scene\": FILE or inline scene, \"moves\": [{\"object\", \"x\", \"y\", "
                                       "\"theta_deg\"[, \"grasp\"]}]}")
      ->required();
  c->add_option("--out", a->out, "new folder: observations.json, recording.json, glove.pb, frames/")->required();
  c->add_option("--seed", a->options.seed, "who the person is, and their variation")->capture_default_str();
  c->add_option("--person-speed", a->options.person_speed, "divides the person's durations (0.2 .. 5)")
      ->capture_default_str();
  c->add_option("--calibration", a->calibration, "the scene camera's calibration (default: calibrate now)");
  c->add_option("--models", a->models, "folder of object models (default: teach the scene's objects now)");
  c->add_option("--grasp-model", a->grasp_model,
                "grasp recognizer model (grasp train; default: an HMM trained now on emulated users 901-903)");
  c->add_option("--white-glove-noise", a->white_glove_noise_m,
                "the person's glove with white noise of this std per axis (m) instead of a tracker's error");
  a->con.addOptions(c);
  c->callback([a] {
    if (fs::exists(a->out)) throw Error(a->out + " exists: give a new folder for the recording");
    const teaching::TeachingScript script = teaching::loadScript(a->script);
    if (a->white_glove_noise_m >= 0) a->options.white_glove_noise_m = a->white_glove_noise_m;
    const robot::VisionSetupSources sources{a->calibration, a->models};
    robot::checkVisionSetupSources(sources);  // before a simulator starts
    if (!a->con.link_url.empty() && (a->calibration.empty() || a->models.empty()))
      throw Error("teach record with --link needs --calibration and --models");
    a->con.no_ground_truth = true;
    link::LinkClient& link = a->con.open();
    link::SimClient sim = a->con.sim("the simulator's camera and person");
    const sim::Scene scene = robot::withArmOutOfView(script.scene);
    sim.loadScene(scene);
    teaching::checkDemonstration(sim, script.moves, a->options);  // before calibrating and teaching
    auto recognizer = teachingGraspRecognizer(a->grasp_model);
    const robot::VisionSetup setup = robot::setUpVision(sim, scene, sources);
    if (setup.models.empty()) throw Error("teach record: no object of the scene could be learned");
    const teaching::RecordedDemonstration rec =
        teaching::recordDemonstration(link, sim, setup.calibration, setup.models, *recognizer, script.moves, a->options);
    teaching::writeRecording(a->out, rec);
    const teaching::RecordingReport report = teaching::recordingReport(rec, a->out);
    printReport(report, a->con.json, recordText(report));
  });
}

struct LearnArgs {
  std::vector<std::string> dirs, advice;
  std::string out;
  double min_dist_m = 0.10;
  bool json = false;
};

void addLearn(CLI::App* teach) {
  auto* c = teach->add_subcommand("learn", "learn states, sequences, constraints and goal (5.4) from recorded "
                                           "demonstrations (teach record folders)");
  auto a = std::make_shared<LearnArgs>();
  c->add_option("dirs", a->dirs, "recording folders (each with observations.json)")->required();
  c->add_option("--out", a->out, "task model file (JSON)")->required();
  c->add_option("--advice", a->advice, "human advice (5.3.4): \"X first\" or \"X before Y\" (repeatable)");
  c->add_option("--min-cluster-distance", a->min_dist_m, "state generation: smallest distance between states (m)")
      ->capture_default_str();
  c->add_flag("--json", a->json, "print the task as JSON");
  c->callback([a] {
    if (!(a->min_dist_m > 0) || !std::isfinite(a->min_dist_m)) throw Error("--min-cluster-distance must be positive");
    task::DemonstrationSet all;
    for (const std::string& d : a->dirs) {
      const std::string path = (fs::path(d) / "observations.json").string();
      if (!fs::exists(path)) throw Error(d + ": no observations.json (not a teach record folder)");
      task::DemonstrationSet one;
      readJsonFile(path, one);
      for (const auto& demo : one.demonstrations()) *all.add_demonstrations() = demo;
    }
    task::StateGenerationOptions opt;
    opt.min_cluster_distance_m = a->min_dist_m;
    task::TaskModel model = task::learnTask(task::demonstrationsFromSpec(all, "the recordings"), opt);
    std::vector<task::Constraint> advised;
    for (const std::string& adv : a->advice)
      for (const auto& c : task::adviceConstraints(model, adv)) {
        model.constraints.push_back(c);
        advised.push_back(c);
      }
    google::protobuf::Struct doc = task::taskToJson(model);
    auto* list = (*doc.mutable_fields())["advice"].mutable_list_value();
    for (const std::string& adv : a->advice) list->add_values()->set_string_value(adv);
    writeFileAtomic(a->out, reportJson(doc));
    std::string text = task::formatTask(model);
    if (!advised.empty()) text += std::to_string(advised.size()) + " constraint(s) from advice\n";
    printReport(doc, a->json, text + "written to " + a->out);
  });
}

void addShow(CLI::App* teach) {
  auto* c = teach->add_subcommand("show", "print a learned task: states (Table 5.6), sequences (Table 5.7), "
                                          "constraints and goal");
  auto path = std::make_shared<std::string>();
  auto json = std::make_shared<bool>(false);
  c->add_option("task", *path, "task model file (teach learn or task learn --out)")->required();
  c->add_flag("--json", *json, "print it as JSON");
  c->callback([path, json] {
    google::protobuf::Struct doc;
    readJsonStruct(*path, doc);
    const task::TaskModel model = task::taskFromJson(doc, *path);
    std::string text = task::formatTask(model);
    text.pop_back();
    printReport(task::taskToJson(model), *json, text);
  });
}

struct EvalArgs {
  teaching::TeachingExperimentOptions options;
  std::string starts = "1,2,3";
  int run_from = 4;
  robot::VisionSetupSources sources;
  std::string grasp_model;
  int max_replans = 2;
  Connection con;
};

task::Move moveOf(const sim::DemonstrationMove& m) {
  task::Move o;
  o.set_object(m.object());
  o.set_x(m.x());
  o.set_y(m.y());
  o.set_theta_deg(m.theta_deg());
  o.set_grasp(m.grasp());
  return o;
}

teaching::TeachEvalReport evalReport(const teaching::TeachingExperimentResult& r,
                                     const teaching::TeachingExperimentOptions& o) {
  teaching::TeachEvalReport rep;
  const google::protobuf::Struct doc = task::taskToJson(r.task);
  *rep.mutable_states() = doc.fields().at("states").list_value();
  *rep.mutable_sequences() = doc.fields().at("sequences").list_value();
  for (const auto& c : r.task.constraints) rep.add_constraints(c.first + "<" + c.second);
  for (const auto& g : r.task.goal) rep.add_goal(g);
  rep.set_tape_first(r.first_object_first);
  teaching::TeachEvalRun* run = rep.mutable_run();
  run->set_success(r.run_success);
  run->set_position_error_m(r.run_position_error_m);
  run->set_yaw_error_deg(r.run_yaw_error_deg);
  run->set_start(uint32_t(o.run_start + 1));
  run->set_goal(uint32_t(o.goal + 1));
  run->set_outcome(task_robot::outcomeName(r.run.outcome));
  run->set_reason(r.run.reason);
  run->set_replans(uint32_t(r.run.replans));
  run->set_sim_time_s(r.run.sim_time_s);
  for (size_t i = 0; i < r.demonstrations.size(); ++i) {
    const auto& d = r.demonstrations[i];
    teaching::TeachEvalDemonstration* j = rep.add_demonstrations();
    j->set_start(uint32_t(d.start + 1));
    j->set_seed(uint32_t(o.first_seed + i));
    for (const auto& m : d.script) *j->add_script() = moveOf(m);
    *j->mutable_observed() = teaching::observations(d.recording).moves();
    for (const auto& g : d.person_grasps) j->add_person_grasps(g);
    j->set_moves_match(d.moves_match);
    j->set_max_position_error_m(d.max_position_error_m);
    j->set_max_yaw_error_deg(d.max_yaw_error_deg);
    for (const auto& w : d.recording.warnings) j->add_warnings(w);
  }
  return rep;
}

std::string evalText(const teaching::TeachEvalReport& rep, const teaching::TeachingExperimentResult& r) {
  std::ostringstream t;
  char line[256];
  for (const auto& d : rep.demonstrations()) {
    std::snprintf(line, sizeof(line), "demonstration from configuration %u (person %u): ", d.start(), d.seed());
    t << line;
    for (int k = 0; k < d.observed_size(); ++k) t << (k ? ", " : "") << d.observed(k).object() << " (" << d.observed(k).grasp() << ")";
    std::snprintf(line, sizeof(line), "; against the script %s, at most %.1f mm, %.1f deg\n",
                  d.moves_match() ? "the same moves" : "DIFFERENT moves", d.max_position_error_m() * 1000,
                  d.max_yaw_error_deg());
    t << line;
  }
  t << task::formatTask(r.task);
  t << "tape first: " << (rep.tape_first() ? "yes" : "no") << "\n";
  const auto& run = rep.run();
  std::snprintf(line, sizeof(line), "run from configuration %u: %s (%s%s%s), %.1f mm, %.1f deg from configuration %u, "
                "%u re-plan(s), %.1f s of robot time",
                run.start(), run.success() ? "success" : "FAILED", run.outcome().c_str(),
                run.reason().empty() ? "" : ": ", run.reason().c_str(), run.position_error_m() * 1000,
                run.yaw_error_deg(), run.goal(), run.replans(), run.sim_time_s());
  t << line;
  return t.str();
}

void addEval(CLI::App* teach) {
  auto* c = teach->add_subcommand("eval", "the experiment of 5.5.4.2: the person shows one task from configurations "
                                          "1, 2, 3 (tape first); the robot learns it from what it saw and does it "
                                          "from configuration 4");
  auto a = std::make_shared<EvalArgs>();
  c->add_option("--starts", a->starts, "configurations (1-6) the person's demonstrations start from")
      ->capture_default_str();
  c->add_option("--run-from", a->run_from, "configuration (1-6) the robot's own run starts from")->capture_default_str();
  c->add_option("--first-seed", a->options.first_seed, "demonstration i is performed by person first-seed + i")
      ->capture_default_str();
  c->add_option("--calibration", a->sources.calibration_path, "the scene camera's calibration (default: calibrate now)");
  c->add_option("--models", a->sources.models_dir, "folder of object models (default: teach the objects now)");
  c->add_option("--grasp-model", a->grasp_model,
                "grasp recognizer model (grasp train; default: an HMM trained now on emulated users 901-903)");
  c->add_option("--max-replans", a->max_replans, "re-plans allowed in the robot's run")->capture_default_str();
  c->add_option("--person-speed", a->options.record.person_speed, "divides the person's durations (0.2 .. 5)")
      ->capture_default_str();
  a->con.addOptions(c);
  c->callback([a] {
    a->options.demonstration_starts.clear();
    for (double v : parseList(a->starts, "--starts", 1, 6)) {
      if (v != std::floor(v) || v < 1 || v > 5) throw Error("--starts: configurations 1 to 5 (6 is the goal)");
      a->options.demonstration_starts.push_back(int(v) - 1);
    }
    if (a->run_from < 1 || a->run_from > 5) throw Error("--run-from: a configuration 1 to 5 (6 is the goal)");
    a->options.run_start = a->run_from - 1;
    task_robot::checkMaxReplans(a->max_replans);
    robot::checkVisionSetupSources(a->sources);
    if (!a->con.link_url.empty() && (a->sources.calibration_path.empty() || a->sources.models_dir.empty()))
      throw Error("teach eval with --link needs --calibration and --models");
    const auto t0 = std::chrono::steady_clock::now();
    auto recognizer = teachingGraspRecognizer(a->grasp_model);
    a->con.no_ground_truth = true;
    link::LinkClient& link = a->con.open();
    link::SimClient sim = a->con.sim("the simulator's camera and person");
    const sim::Scene first = teaching::teachingScene(a->options.demonstration_starts.front());
    sim.loadScene(first);
    std::fprintf(stderr, "setting up vision (calibration, objects)\n");
    const robot::VisionSetup setup = robot::setUpVision(sim, first, a->sources);
    task_robot::RunOptions run_options;
    run_options.max_replans = a->max_replans;
    const teaching::TeachingExperimentResult r = teaching::runTeachingExperiment(
        link, sim, setup.calibration, setup.models, *recognizer,
        [&](const task::Scene& scene, const std::vector<task::ObjectOrder>& orders) {
          return task_robot::runTaskWithVision(link, sim, scene, orders, setup, run_options);
        },
        a->options, [](const std::string& s) { std::fprintf(stderr, "%s\n", s.c_str()); });
    teaching::TeachEvalReport rep = evalReport(r, a->options);
    rep.set_wall_time_s(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
    printReport(rep, a->con.json, evalText(rep, r));
    if (!r.run_success) throw Error("teach eval: the robot's run of the learned task failed");
  });
}

struct ImitateArgs {
  std::string goal_image, scene;
  robot::VisionSetupSources sources;
  int max_replans = 2;
  Connection con;
};

void addImitate(CLI::App* teach) {
  auto* c = teach->add_subcommand("imitate", "an image of the target configuration as the demonstration (5.5.2): "
                                             "the robot finds the objects in it and puts them there");
  auto a = std::make_shared<ImitateArgs>();
  c->add_option("--goal-image", a->goal_image, "the scene camera's view of the goal (camera snap)")->required();
  c->add_option("--task-scene", a->scene, "planner scene (JSON SceneSpec: types, grasps, workspace, start poses); "
                                          "default: `apprentice task robot-scene`");
  c->add_option("--calibration", a->sources.calibration_path, "the scene camera's calibration (default: calibrate now)");
  c->add_option("--models", a->sources.models_dir, "folder of object models (default: teach the objects now)");
  c->add_option("--max-replans", a->max_replans, "re-plans allowed")->capture_default_str();
  a->con.addOptions(c, true);
  c->callback([a] {
    task_robot::checkMaxReplans(a->max_replans);
    robot::checkVisionSetupSources(a->sources);
    cv::Mat goal;
    try {
      goal = vision::readImage(a->goal_image);
    } catch (const Error& e) {
      throw Error(std::string("cannot read the goal image: ") + e.what());
    }
    if (goal.channels() != 3) throw Error(a->goal_image + ": the goal image must be a colour image of the scene camera");
    if (!a->con.link_url.empty() && (a->sources.calibration_path.empty() || a->sources.models_dir.empty()))
      throw Error("teach imitate with --link needs --calibration and --models");
    if (!a->con.scene_path.empty())
      throw Error("teach imitate takes its world from --task-scene (the planner scene), not --scene");
    task::Scene scene = a->scene.empty() ? task::sceneFromSpec(task_robot::robotSceneSpec(), "default robot scene")
                                         : task::loadScene(a->scene);
    const sim::Scene world = robot::withArmOutOfView(task_robot::simSceneFor(scene));
    a->con.no_ground_truth = true;
    link::LinkClient& link = a->con.open();
    link::SimClient sim = a->con.sim("the simulator's camera");
    if (a->con.process) sim.loadScene(world);
    const robot::VisionSetup setup = robot::setUpVision(sim, world, a->sources);
    if (goal.size() != cv::Size(setup.calibration.width_px, setup.calibration.height_px))
      throw Error(a->goal_image + ": " + std::to_string(goal.cols) + " x " + std::to_string(goal.rows) +
                  " pixels, but the calibrated camera's images are " + std::to_string(setup.calibration.width_px) +
                  " x " + std::to_string(setup.calibration.height_px));
    teaching::TeachImitateReport rep;
    rep.set_goal_image(a->goal_image);
    const std::vector<vision::PerceivedObject> seen =
        vision::perceiveTableObjects(setup.calibration, goal, setup.models);
    std::ostringstream t;
    for (auto& ob : scene.objects) {
      ob.target.reset();
      for (const auto& p : seen)
        if (p.name == ob.name) {
          ob.target = task::Pose2{p.x_m, p.y_m, task::degToRad(p.theta_deg)};
          task::Move* m = rep.add_goal();
          m->set_object(p.name);
          m->set_x(p.x_m);
          m->set_y(p.y_m);
          m->set_theta_deg(p.theta_deg);
          char line[160];
          std::snprintf(line, sizeof(line), "goal: %s at (%.3f, %.3f) m, %.1f deg\n", p.name.c_str(), p.x_m, p.y_m,
                        p.theta_deg);
          t << line;
        }
      if (!ob.target) {
        rep.add_not_in_goal(ob.name);
        t << "goal: " << ob.name << " not in the goal image (left where it is, or moved out of the way)\n";
      }
    }
    if (rep.goal_size() == 0) throw Error(a->goal_image + ": none of the scene's objects is seen in the goal image");
    task_robot::RunOptions opt;
    opt.max_replans = a->max_replans;
    const task_robot::RunResult r = task_robot::runTaskWithVision(link, sim, scene, {}, setup, opt);
    *rep.mutable_run() = task_robot::runReport(r);
    t << (r.success ? "success" : std::string("FAILED (") + task_robot::outcomeName(r.outcome) + "): " + r.reason)
      << ", " << r.replans << " re-plan(s)";
    printReport(rep, a->con.json, t.str());
    if (!r.success) throw Error(std::string("teach imitate failed (") + task_robot::outcomeName(r.outcome) + "): " + r.reason);
  });
}

static CommandRegistrar reg([](CLI::App& root) {
  auto* teach = subcommandGroup(root, "teach", kTeachHelp);
  addRecord(teach);
  addLearn(teach);
  addShow(teach);
  addEval(teach);
  addImitate(teach);
});

}  // namespace
}  // namespace apprentice::cli
