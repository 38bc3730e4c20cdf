#include "sim/board/simulated_board.h"

#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <utility>

#include "common/error.h"
#include "firmware/core/board_storage.h"
#include "sim/glove/glove_samples.h"
#include "sim/link/sim_endpoint_server.h"
#include "sim/person/hand_parts.h"
#include "sim/robot/pose_conversions.h"
#include "wire/frame.h"

namespace apprentice::sim {

namespace {

/// The firmware's static storage holds one board's firmware at a time.
bool g_static_firmware_in_use = false;

/// Plays a shared operator on the glove, so the board can still ask the operator for its
/// status while the glove owns the source.
class SharedOperatorMotion final : public HandMotionSource {
 public:
  explicit SharedOperatorMotion(std::shared_ptr<Teleoperator> op) : op_(std::move(op)) {}
  bool poseAt(double t_s, hal::SensorPose out[hal::kGloveSensors]) override { return op_->poseAt(t_s, out); }

 private:
  std::shared_ptr<Teleoperator> op_;
};

/// Plays a shared demonstrating person on the glove, so the board can still ask them what
/// the hand holds while the glove owns the source.
class SharedPersonMotion final : public HandMotionSource {
 public:
  explicit SharedPersonMotion(std::shared_ptr<DemonstratingPerson> p) : p_(std::move(p)) {}
  bool poseAt(double t_s, hal::SensorPose out[hal::kGloveSensors]) override { return p_->poseAt(t_s, out); }

 private:
  std::shared_ptr<DemonstratingPerson> p_;
};

std::string newStorePath() {
  char tmpl[] = "/tmp/apprentice-nv-XXXXXX";
  const int fd = mkstemp(tmpl);
  if (fd < 0) throw Error("cannot create a temporary store file in /tmp");
  close(fd);
  unlink(tmpl);  // SimNvStore creates it fresh (fully erased)
  return tmpl;
}

uint64_t micros(double t_s) { return static_cast<uint64_t>(std::llround(t_s * 1e6)); }

}  // namespace

SimulatedBoard::SimulatedBoard(hal::ByteLink& link, const BoardOptions& o)
    : has_cameras_(o.devices.cameras),
      ground_truth_(o.ground_truth),
      clock_(world_),
      arm_(world_),
      gripper_(world_),
      glove_(clock_, o.glove_seed, o.glove_noise_m),
      store_path_(o.store_path.empty() ? newStorePath() : o.store_path),
      temp_store_(o.store_path.empty()),
      store_(std::make_unique<SimNvStore>(store_path_, fw::StoreLayout::kMinimumSize)),
      hal_{clock_, link, *store_,
           {o.devices.arm ? &arm_ : nullptr, o.devices.gripper ? &gripper_ : nullptr,
            o.devices.glove ? &glove_ : nullptr},
           kBoardName, &random_},
      pacer_(o.speedup) {
  world_.loadScene(o.scene);
  cameras_.loadScene(world_.scene());
  if (o.viewer) viewer_ = std::make_unique<SimViewer>(std::string("apprentice-firmware: ") + kBoardName);
  if (o.static_firmware) {
    if (g_static_firmware_in_use) throw Error("the static firmware storage is in use by another board");
    firmware_ = &fw::constructBoardFirmware(hal_, o.firmware);
    g_static_firmware_in_use = static_firmware_ = true;
  } else {
    owned_firmware_ = std::make_unique<fw::Firmware>(hal_, o.firmware);
    firmware_ = owned_firmware_.get();
  }
  if (firmware_->init() != hal::Status::kOk) {
    if (static_firmware_) g_static_firmware_in_use = false;
    throw Error("firmware init failed: the board's devices did not answer");
  }
}

SimulatedBoard::~SimulatedBoard() {
  if (static_firmware_) {
    firmware_->~Firmware();
    g_static_firmware_in_use = false;
  }
  store_.reset();
  if (temp_store_) unlink(store_path_.c_str());
}

void SimulatedBoard::tick() {
  firmware_->tick();
  moveHeldObject();
  world_.step();
  if (has_cameras_ && frames_.due(clock_.micros())) {
    try {
      frames_.add(cameras_.grab(frames_.camera(), world_, clock_.micros(), personParts()));
    } catch (const std::exception&) {  // the camera cannot render: the stream ends
      frames_.stop();
    }
  }
  if (viewer_ && clock_.micros() >= next_view_us_) {
    viewer_->show(viewerFrame());
    next_view_us_ = clock_.micros() + 33333;  // 30 frames a second of firmware time
  }
}

ViewerFrame SimulatedBoard::viewerFrame() const {
  ViewerFrame f;
  auto solid = [&](const VisualPart& part, double r, double g, double b) {
    ViewerSolid s;
    s.part = part;
    s.rgb[0] = r, s.rgb[1] = g, s.rgb[2] = b;
    f.solids.push_back(s);
  };
  const Scene& scene = world_.scene();
  VisualPart table;
  table.size_m[0] = scene.table().size_m().x();
  table.size_m[1] = scene.table().size_m().y();
  table.size_m[2] = scene.table().size_m().z();
  Eigen::Isometry3d top = Eigen::Isometry3d::Identity();
  top.translation() = Eigen::Vector3d(scene.table().center_m().x(), scene.table().center_m().y(),
                                      scene.table().center_m().z() - table.size_m[2] / 2);
  table.pose = rigidPoseOf(top);
  solid(table, 0.80, 0.72, 0.60);
  const std::vector<ObjectPose> poses = world_.objectPoses();
  for (const SceneObject& o : scene.objects()) {
    VisualPart part;
    part.shape = o.shape() == SceneObject::SHAPE_CYLINDER ? VisualPart::Shape::kCylinder : VisualPart::Shape::kBox;
    part.size_m[0] = o.size_m().x();
    part.size_m[1] = o.shape() == SceneObject::SHAPE_CYLINDER ? o.size_m().x() : o.size_m().y();
    part.size_m[2] = o.size_m().z();
    for (const ObjectPose& p : poses)
      if (p.name() == o.name()) part.pose = rigidPoseOf(isometryOf(p.pose()));
    unsigned rgb = 0x3c78d8;  // textured or uncoloured objects: blue
    if (o.color().size() == 7) rgb = unsigned(std::strtoul(o.color().c_str() + 1, nullptr, 16));
    solid(part, ((rgb >> 16) & 255) / 255.0, ((rgb >> 8) & 255) / 255.0, (rgb & 255) / 255.0);
  }
  for (const VisualPart& p : world_.robotParts()) solid(p, 1.0, 0.5, 0.0);  // the arm in orange
  for (const VisualPart& p : personParts()) solid(p, 0.95, 0.80, 0.70);
  const char* motion = "idle";
  switch (firmware_->motion()) {
    case apprentice_link_MotionState_MOTION_TELEOP: motion = "teleoperation"; break;
    case apprentice_link_MotionState_MOTION_IDLE: motion = "idle"; break;
    default: motion = "moving"; break;
  }
  char text[160];
  std::snprintf(text, sizeof(text), "firmware time %.2f s, arm %s", static_cast<double>(clock_.micros()) * 1e-6, motion);
  f.text = text;
  const fw::VirtualFixture& fixture = firmware_->fixture();
  if (firmware_->motion() == apprentice_link_MotionState_MOTION_TELEOP && fixture.loaded()) {
    // The learned lines through the tool, the active state's thick and red.
    const RigidPose tcp = world_.toolPose();
    for (int i = 0; i < fixture.states(); ++i) {
      const float* d = fixture.model().states[i].direction;
      ViewerLine l;
      for (int k = 0; k < 3; ++k) {
        l.from_m[k] = tcp.position_m[k] - 0.15 * d[k];
        l.to_m[k] = tcp.position_m[k] + 0.15 * d[k];
      }
      if (i == fixture.state()) {
        l.rgb[0] = 0.9, l.rgb[1] = 0.1, l.rgb[2] = 0.1;
        l.thickness_px = 5;
      }
      f.lines.push_back(l);
    }
    std::snprintf(text + std::strlen(text), sizeof(text) - std::strlen(text), "; fixture state %d of %d, k = %.2f",
                  fixture.state() + 1, fixture.states(), static_cast<double>(fixture.fixturingFactor()));
    f.text = text;
  }
  return f;
}

void SimulatedBoard::run(SimEndpointServer* endpoint, const volatile sig_atomic_t* stop, double duration_s) {
  const uint64_t end_us = duration_s > 0 ? micros(duration_s) : 0;
  const SimRequestHandler handler = [this](const SimRequest& r) { return handle(r); };
  while (!*stop) {
    if (endpoint) endpoint->poll(handler);
    tick();
    if (end_us != 0 && clock_.micros() >= end_us) break;
    pacer_.wait(world_.time_us());
  }
}

SimResponse SimulatedBoard::handle(const SimRequest& request) {
  SimResponse r;
  try {
    serve(request, r);
    r.set_ok(true);
    if (ground_truth_)
      for (const ObjectPose& p : world_.objectPoses()) *r.add_poses() = p;
  } catch (const std::exception& e) {
    r.Clear();
    r.set_ok(false);
    r.set_error(e.what());
  }
  r.set_id(request.id());
  r.set_time_us(clock_.micros());
  return r;
}

void SimulatedBoard::serve(const SimRequest& req, SimResponse& resp) {
  if (!ground_truth_ && (req.body_case() == SimRequest::kGetPoses || req.body_case() == SimRequest::kGetCameras)) {
    ++ground_truth_refused_;
    throw Error("ground truth is refused on this board until reveal_ground_truth (apprentice-firmware "
                "--no-ground-truth): perceive instead");
  }
  switch (req.body_case()) {
    case SimRequest::kRevealGroundTruth:
      ground_truth_ = true;
      break;
    case SimRequest::kLoadScene:
      loadScene(req.load_scene());
      break;
    case SimRequest::kGetPoses:
    case SimRequest::kGetTime:
      break;
    case SimRequest::kStartOperator: {
      const StartOperator& so = req.start_operator();
      std::vector<Eigen::Vector3d> path;
      for (const auto& p : so.path_m()) path.emplace_back(p.x(), p.y(), p.z());
      startOperator(std::move(path), TeleoperatorOptions::fromProto(so.options()), so.seed());
      *resp.mutable_operator_status() = operatorStatus();
      break;
    }
    case SimRequest::kGetOperator:
      *resp.mutable_operator_status() = operatorStatus();
      break;
    case SimRequest::kStopOperator:
      stopOperator();
      *resp.mutable_operator_status() = operatorStatus();
      break;
    case SimRequest::kPlayGlove:
      playGlove(req.play_glove());
      break;
    case SimRequest::kGloveNoiseM:
      glove_.setNoise(req.glove_noise_m());
      break;
    case SimRequest::kGrabFrame:
      *resp.mutable_frame() = cameras().grab(req.grab_frame(), world_, clock_.micros(), personParts());
      break;
    case SimRequest::kStartDemonstration: {
      const Demonstration& d = req.start_demonstration();
      std::vector<ScriptedMove> moves;
      for (const DemonstrationMove& m : d.moves())
        moves.push_back(ScriptedMove{m.object(), m.x(), m.y(), m.theta_deg(), m.grasp()});
      std::optional<double> white;
      if (d.has_white_glove_noise_m()) white = d.white_glove_noise_m();
      const double speed = d.speed() == 0 ? 1.0 : d.speed();
      if (d.check_only()) planDemonstration(std::move(moves), d.seed(), speed, white);
      else startDemonstration(std::move(moves), d.seed(), speed, white);
      *resp.mutable_demonstration() = demonstrationStatus();
      break;
    }
    case SimRequest::kGetDemonstration:
      *resp.mutable_demonstration() = demonstrationStatus();
      break;
    case SimRequest::kShowTarget:
      cameras().showTarget(req.show_target());
      break;
    case SimRequest::kGetCameras:
      for (const CameraSpec& c : cameras().truth(world_)) *resp.add_cameras() = c;
      break;
    case SimRequest::kStreamFrames: {
      std::vector<std::string> names;
      for (const CameraSpec& c : cameras().cameras()) names.push_back(c.name());
      frames_.configure(req.stream_frames(), names, clock_.micros());
      *resp.mutable_frame_stream() = frames_.status();
      break;
    }
    case SimRequest::kTakeFrames:
      // What fits in one answer, with room for the status and the poses.
      frames_.take(req.take_frames(), wire::kMaxSimMessageSize - 64 * 1024, *resp.mutable_frames());
      *resp.mutable_frame_stream() = frames_.status();
      break;
    case SimRequest::kLiveGlove:
      *resp.mutable_live_glove() = liveGlove(req.live_glove());
      break;
    case SimRequest::kMoveObject:
      moveObject(req.move_object().name(), req.move_object().pose());
      break;
    case SimRequest::BODY_NOT_SET:
      throw Error("sim request " + std::to_string(req.id()) + ": no body");
    default:
      throw Error("sim request " + std::to_string(req.id()) + ": not supported by this simulator");
  }
}

SimCameras& SimulatedBoard::cameras() {
  if (!has_cameras_) throw Error("this board has no cameras");
  return cameras_;
}

void SimulatedBoard::loadScene(const Scene& scene) {
  const uint64_t before = world_.time_us();
  // Everything is checked before anything changes: on a bad scene the old world stays.
  const Scene valid = validateScene(scene);
  SimCameras cameras = cameras_;
  cameras.loadScene(valid);
  stopDemonstration();  // the person planned on the old world's objects
  frames_.stop();  // queued frames stay
  world_.loadScene(valid);
  cameras_ = std::move(cameras);
  clock_.worldRestarted(before);
  firmware_->holdCurrentPosition();
  pacer_.reset();
}

LiveGloveStatus SimulatedBoard::liveGlove(const LiveGlove& poses) {
  if (live_on_glove_) {
    live_->take(poses);
  } else if (poses.poses_size() > 0) {
    auto next = std::make_shared<LiveHand>(glove_.lastTruePoses());
    next->take(poses);  // throws on a bad pose: the glove plays on as before
    if (operator_) operator_->stop();
    operator_on_glove_ = false;
    stopDemonstration();
    glove_.load(std::make_unique<LiveHandMotion>(next));
    live_ = std::move(next);
    live_on_glove_ = true;
  }
  LiveGloveStatus s = live_ ? live_->status() : LiveGloveStatus();
  s.set_active(live_on_glove_);
  return s;
}

void SimulatedBoard::moveObject(const std::string& name, const Pose3& pose) {
  if (held_move_ >= 0 && person_ && person_->move(static_cast<size_t>(held_move_)).object == name)
    throw Error("move_object: the demonstrating person holds \"" + name + "\"");
  // The world as it is now with the object at its new pose must be one a scene load accepts.
  Scene now = world_.scene();
  const std::vector<ObjectPose> poses = world_.objectPoses();
  bool found = false;
  for (SceneObject& o : *now.mutable_objects()) {
    for (const ObjectPose& p : poses)
      if (p.name() == o.name()) *o.mutable_pose() = p.pose();
    if (o.name() == name) {
      *o.mutable_pose() = pose;
      found = true;
    }
  }
  if (!found) throw Error("move_object: no object named \"" + name + "\" in the scene");
  Scene checked;
  try {
    checked = validateScene(now);
  } catch (const Error& e) {
    throw Error(std::string("move_object: ") + e.what());
  }
  Pose3 valid;
  for (const SceneObject& o : checked.objects())
    if (o.name() == name) valid = o.pose();
  const double zero[3] = {0, 0, 0};
  world_.setObjectPose(name, rigidPoseOf(isometryOf(valid)), zero, zero);
}

void SimulatedBoard::startOperator(std::vector<Eigen::Vector3d> path_m, const TeleoperatorOptions& options,
                                   uint64_t seed) {
  // Everything is checked before anything changes: a bad request leaves the glove, its noise
  // and any running operator as they were. The hand starts where the glove last saw it, so
  // the firmware sees no jump.
  const hal::SensorPose& hand = glove_.lastTruePose(0);
  auto next = std::make_shared<Teleoperator>(
      std::move(path_m), options, seed,
      [this] {
        const RigidPose tcp = world_.toolPose();
        return Eigen::Vector3d(tcp.position_m[0], tcp.position_m[1], tcp.position_m[2]);
      },
      Eigen::Vector3d(hand.position_m[0], hand.position_m[1], hand.position_m[2]));
  if (operator_) operator_->stop();
  stopDemonstration();
  live_on_glove_ = false;
  glove_.setNoise(options.glove_noise_m);
  glove_.load(std::make_unique<SharedOperatorMotion>(next));
  operator_ = std::move(next);
  operator_on_glove_ = true;
  operator_start_us_ = clock_.micros();
}

void SimulatedBoard::stopOperator() {
  // The hand rests where it is, whether the operator (or a live hand) was playing or not.
  stopDemonstration();
  live_on_glove_ = false;
  if (operator_ && operator_on_glove_) operator_->stop();
  else glove_.load(std::make_unique<RestingHand>(glove_.lastTruePoses()));
}

void SimulatedBoard::playGlove(const grasp::GloveRecording& recording) {
  if (recording.frames_size() == 0)
    glove_.load(nullptr);
  else  // throws on a bad recording: the glove plays on as before
    glove_.load(std::make_unique<KeyframeHandMotion>(keyframesFromRecording(recording)));
  if (operator_) operator_->stop();  // the glove no longer plays the operator
  operator_on_glove_ = false;
  live_on_glove_ = false;
  stopDemonstration();
}

std::shared_ptr<DemonstratingPerson> SimulatedBoard::planDemonstration(std::vector<ScriptedMove> moves, uint64_t seed,
                                                                      double speed,
                                                                      std::optional<double> white_glove_noise_m) const {
  if (white_glove_noise_m && (!std::isfinite(*white_glove_noise_m) || *white_glove_noise_m < 0 ||
                              *white_glove_noise_m > 0.05))
    throw Error("demonstration: white_glove_noise_m must be in [0, 0.05]");
  return std::make_shared<DemonstratingPerson>(world_.scene(), world_.objectPoses(), std::move(moves), seed, speed);
}

void SimulatedBoard::startDemonstration(std::vector<ScriptedMove> moves, uint64_t seed, double speed,
                                        std::optional<double> white_glove_noise_m) {
  // The script and the noise are checked (planning throws) before anything changes.
  auto next = planDemonstration(std::move(moves), seed, speed, white_glove_noise_m);
  if (white_glove_noise_m) glove_.setNoise(*white_glove_noise_m);
  else glove_.setTrackerNoise(GloveNoise{});
  glove_.reseed(seed ^ 0x676c6f7665ULL);  // the glove's noise belongs to this demonstration
  if (operator_) operator_->stop();
  operator_on_glove_ = false;
  live_on_glove_ = false;
  stopDemonstration();
  glove_.load(std::make_unique<SharedPersonMotion>(next));
  person_ = std::move(next);
  person_on_glove_ = true;
  person_stopped_ = false;
  person_start_us_ = clock_.micros();
  held_move_ = -1;
}

void SimulatedBoard::stopDemonstration() {
  if (!person_ || !person_on_glove_) return;
  if (demonstrationTime_s() < person_->endTime_s()) {
    person_stopped_ = true;
    person_stop_us_ = clock_.micros();
  }
  person_on_glove_ = false;
  held_move_ = -1;  // physics takes the object from where it is
}

double SimulatedBoard::demonstrationTime_s() const {
  const uint64_t now = person_stopped_ ? person_stop_us_ : clock_.micros();
  return static_cast<double>(now - person_start_us_) * 1e-6;
}

void SimulatedBoard::moveHeldObject() {
  if (!person_ || !person_on_glove_) return;
  const double t = demonstrationTime_s();
  const int holding = person_->holdingAt(t);
  if (held_move_ >= 0 && holding != held_move_) {
    // The release: the object stands at the scripted pose, at rest, and settles physically.
    const size_t m = static_cast<size_t>(held_move_);
    const double zero[3] = {0, 0, 0};
    world_.setObjectPose(person_->move(m).object, rigidPoseOf(person_->placedPose(m)), zero, zero);
    held_move_ = -1;
  }
  if (holding < 0) return;
  const std::string& object = person_->move(static_cast<size_t>(holding)).object;
  if (holding != held_move_) {  // the hand just closed: it holds the object where it is
    hand_from_object_ = person_->handPoseAt(t).inverse() * isometryOf(world_.objectPose(object));
    held_move_ = holding;
  }
  // The pose now and the velocity that carries it to the hand's next pose in one period.
  const double dt = world_.controlPeriod_us() * 1e-6;
  const Eigen::Isometry3d now = person_->handPoseAt(t) * hand_from_object_;
  const Eigen::Isometry3d next = person_->handPoseAt(t + dt) * hand_from_object_;
  const Eigen::Vector3d v = (next.translation() - now.translation()) / dt;
  const Eigen::AngleAxisd turn(next.linear() * now.linear().transpose());
  const Eigen::Vector3d w = turn.axis() * (turn.angle() / dt);
  world_.setObjectPose(object, rigidPoseOf(now), v.data(), w.data());
}

std::vector<VisualPart> SimulatedBoard::personParts() const {
  if (!person_ || !person_on_glove_) return {};
  const double t = demonstrationTime_s();
  if (t >= person_->endTime_s()) return {};  // done: the person stepped back from the table
  return person_->handParts(t);
}

DemonstrationStatus SimulatedBoard::demonstrationStatus() const {
  DemonstrationStatus s;
  if (!person_) return s;
  const DemonstratingPerson& p = *person_;
  const double t = demonstrationTime_s();
  const bool done = !person_stopped_ && t >= p.endTime_s();
  s.set_active(!person_stopped_ && !done);
  s.set_done(done);
  s.set_stopped(person_stopped_);
  s.set_move(static_cast<uint32_t>(p.moveAt(t)));
  s.set_moves(static_cast<uint32_t>(p.moveCount()));
  s.set_start_us(person_start_us_);
  s.set_end_us(person_start_us_ + micros(p.endTime_s()));
  for (size_t i = 0; i < p.moveCount(); ++i) {
    if (t < p.releaseTime_s(i)) break;
    DemonstratedMoveTimes* m = s.add_completed();
    m->set_object(p.move(i).object);
    m->set_grasp(p.grasp(i));
    m->set_grasp_closed_us(person_start_us_ + micros(p.graspClosedTime_s(i)));
    m->set_released_us(person_start_us_ + micros(p.releaseTime_s(i)));
  }
  return s;
}

OperatorStatus SimulatedBoard::operatorStatus() const {
  OperatorStatus s;
  if (!operator_) return s;
  const Teleoperator& op = *operator_;
  s.set_active(op.active());
  s.set_done(op.done());
  s.set_timed_out(op.timedOut());
  s.set_stopped(op.stopped());
  s.set_segment(static_cast<uint32_t>(op.segment()));
  for (double t : op.segmentStartTimes_s()) s.add_segment_start_us(operator_start_us_ + micros(t));
  s.set_start_us(operator_start_us_);
  if (op.done()) s.set_end_us(operator_start_us_ + micros(op.endTime_s()));
  s.set_progress_m(op.progress_m());
  s.set_path_length_m(op.pathLength_m());
  return s;
}

}  // namespace apprentice::sim
