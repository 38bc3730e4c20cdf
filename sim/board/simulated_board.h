// The simulated board: the one assembly of the robot in simulation, used by apprentice-firmware
// and by every test that runs the firmware on the simulator. It owns the Simbody world, the
// firmware's monotonic clock, the HAL devices the board has (optional slots: arm, parallel
// jaw, glove), the flash store, the firmware itself, the pacer that runs the lockstep loop at
// a multiple of wall time, the cameras, and the sim endpoint's requests (scenes, ground
// truth, camera frames and the frame stream, the simulated operator, the demonstrating person,
// glove playback, live hand poses and noise, objects moved by someone). The link to the host is the caller's: a TCP
// socket or pty in apprentice-firmware, an in-memory byte link in tests.
//
//                       +------------------- SimulatedBoard --------------------+
//   host --link--> ByteLink --> Firmware --hal::Hal--> clock, store, devices:   |
//                        |                              arm + jaw (SimWorld)    |
//   host --sim endpoint--+-> handle(SimRequest)         glove (SimGlove)        |
//                        |     scenes, poses, operator    <- Teleoperator,      |
//                        |     glove playback, noise         recordings,        |
//                        |     live hand poses               LiveHand           |
//                        |     demonstration     <- DemonstratingPerson     |
//                        |     camera frames  <--------  cameras (SimCameras):  |
//                        |                                scene, wrist          |
//                       +--------------------------------------------------------+
#pragma once
#include <signal.h>

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "firmware/core/firmware.h"
#include "hal/hal.h"
#include "proto/sim.pb.h"
#include "sim/board/frame_stream.h"
#include "sim/board/pacer.h"
#include "sim/board/sim_cameras.h"
#include "sim/board/sim_nv_store.h"
#include "sim/board/sim_random.h"
#include "sim/glove/live_hand.h"
#include "sim/glove/sim_glove.h"
#include "sim/operator/teleoperator.h"
#include "sim/person/demonstrating_person.h"
#include "sim/robot/sim_arm.h"
#include "sim/robot/sim_world.h"
#include "sim/viewer/sim_viewer.h"

namespace apprentice::sim {

class SimEndpointServer;

/// Which optional devices the simulated board has (hal::Devices); all by default.
struct BoardDevices {
  bool arm = true;      ///< the UR5-like arm
  bool gripper = true;  ///< the parallel-jaw gripper on it
  bool glove = true;    ///< the data glove
  /// The scene and wrist cameras (sim_cameras.h). Not a HAL device: their frames go to the
  /// host on the sim endpoint, as a USB camera's go over the host's bus.
  bool cameras = true;
};

struct BoardOptions {
  /// The world at power-up (validated as SimWorld::loadScene does).
  Scene scene = defaultScene();
  BoardDevices devices;
  /// File behind the flash store; empty: a new temporary file, removed with the board.
  std::string store_path;
  /// Seed and white position noise (m per axis) of the glove's sensors.
  uint64_t glove_seed = 1;
  double glove_noise_m = 0.015;
  /// Simulated time per wall time for run(); <= 0 runs unpaced.
  double speedup = 1.0;
  fw::FirmwareConfig firmware = fw::defaultFirmwareConfig();
  /// Whether the sim endpoint serves ground truth (object poses, true cameras). false: such
  /// requests are refused and answers carry no poses until a reveal_ground_truth request, so
  /// a run that must perceive cannot read the simulator's state by mistake.
  bool ground_truth = true;
  /// Constructs the firmware in the one static storage of a board (its RAM shows in .bss, as
  /// on a microcontroller; one such board per process at a time). Otherwise on the heap.
  bool static_firmware = false;
  /// Shows the live simulation in Simbody's visualizer (needs a display): the table, the
  /// objects, the arm and gripper, the person's hand, and during teleoperation the fixture's
  /// learned lines through the tool with the active state and its k.
  bool viewer = false;
};

class SimulatedBoard {
 public:
  static constexpr const char* kBoardName = "sim-ur5";

  /// Builds the world, the devices and the store, then constructs and initializes the firmware
  /// on link (which must outlive the board). Throws apprentice::Error on a bad scene or store,
  /// or when the firmware does not start.
  SimulatedBoard(hal::ByteLink& link, const BoardOptions& options = {});
  ~SimulatedBoard();
  SimulatedBoard(const SimulatedBoard&) = delete;
  SimulatedBoard& operator=(const SimulatedBoard&) = delete;

  /// One lockstep tick: the firmware's control tick, then one control period of the world.
  void tick();
  /// Runs the lockstep loop, paced at the speedup, answering the endpoint's requests (if
  /// given) before every tick, until *stop is set or, if duration_s > 0, that much firmware
  /// time has passed.
  void run(SimEndpointServer* endpoint, const volatile sig_atomic_t* stop, double duration_s = 0.0);

  /// Serves one sim-endpoint request. Never throws: a bad request is answered ok = false
  /// with the reason and changes nothing. Every answer carries the request's id, firmware
  /// time and the objects' ground-truth poses (after the request; none while the board refuses ground truth), and for the operator
  /// requests the operator's status.
  SimResponse handle(const SimRequest& request);

  /// Replaces the world by scene; firmware time goes on and the firmware holds the arm where
  /// it now is. A demonstration and a frame stream stop (frames queued stay to be taken). Throws apprentice::Error on a bad scene (the old world stays).
  void loadScene(const Scene& scene);
  /// Starts the simulated operator (thesis ch. 2) on the glove from where the hand is now,
  /// replacing any running one; the glove's noise becomes options.glove_noise_m. Throws
  /// apprentice::Error on a bad path or options (nothing changes then).
  void startOperator(std::vector<Eigen::Vector3d> path_m, const TeleoperatorOptions& options, uint64_t seed);
  /// The operator's status, in firmware time.
  OperatorStatus operatorStatus() const;
  /// The operator started last, for in-process observers; nullptr before the first.
  const Teleoperator* activeOperator() const { return operator_.get(); }
  /// The simulated person performs `moves` on the glove from now on (DemonstratingPerson,
  /// planned on the objects where they stand now), replacing any operator, glove playback or
  /// earlier demonstration (an object a stopped demonstration held is let go where it is).
  /// From the next tick on, while the person's hand holds an object, the board sets the
  /// object's pose before every world step: the hand's pose times the hand-from-object
  /// transform taken from the world when the hand closed; at the release it puts the object
  /// down at the scripted pose at rest and physics takes over. Throws apprentice::Error on a
  /// bad script (nothing changes then). The glove the person wears has a magnetic tracker's
  /// error (GloveNoise's defaults), or white noise of white_glove_noise_m per axis when given.
  void startDemonstration(std::vector<ScriptedMove> moves, uint64_t seed, double speed = 1.0,
                          std::optional<double> white_glove_noise_m = std::nullopt);
  /// Plans the demonstration startDemonstration would start, on the world as it is now, and
  /// throws what it would throw; changes nothing.
  std::shared_ptr<DemonstratingPerson> planDemonstration(std::vector<ScriptedMove> moves, uint64_t seed, double speed,
                                                         std::optional<double> white_glove_noise_m) const;
  /// The demonstration's status, in firmware time (the person's own account: see sim.proto).
  DemonstrationStatus demonstrationStatus() const;
  /// The demonstration started last, for in-process observers; nullptr before the first.
  const DemonstratingPerson* activeDemonstration() const { return person_.get(); }
  /// Someone moves an object: it stands at rest at `pose` from the next step on (see
  /// SimRequest.move_object). Throws apprentice::Error, changing nothing, for an unknown object,
  /// a bad pose, an object the demonstrating person holds, or a pose that puts it into the
  /// table or another object. The robot's links are not checked: a caller that puts an object
  /// into the arm gets the contact forces that follow.
  void moveObject(const std::string& name, const Pose3& pose);
  /// Hands poses from outside to the glove (SimRequest.live_glove): the first call starts the
  /// live hand where the glove's hand is now, replacing any operator, demonstration or
  /// playback. Throws apprentice::Error on a bad pose, taking none (and changing nothing).
  LiveGloveStatus liveGlove(const LiveGlove& poses);
  /// What the viewer shows now (also without a viewer, for tests).
  ViewerFrame viewerFrame() const;
  /// The person's solids the cameras see now: the demonstrating hand and forearm while a
  /// demonstration plays on the glove, none otherwise.
  std::vector<VisualPart> personParts() const;

  SimWorld& world() { return world_; }
  fw::Firmware& firmware() { return *firmware_; }
  const hal::Clock& clock() const { return clock_; }
  /// The glove device (whether or not the board's HAL hands it to the firmware).
  SimGlove& glove() { return glove_; }
  SimNvStore& store() { return *store_; }
  /// The cameras; throws apprentice::Error when the board has none.
  SimCameras& cameras();
  const hal::Hal& hal() const { return hal_; }
  /// Ground-truth requests refused so far (a run without ground truth asked for it).
  uint32_t groundTruthRefused() const { return ground_truth_refused_; }
  bool servesGroundTruth() const { return ground_truth_; }

 private:
  /// Firmware time: the world's time plus that of every earlier world (a scene load restarts
  /// the world's clock, firmware time must not go back).
  class MonotonicClock final : public hal::Clock {
   public:
    explicit MonotonicClock(const SimWorld& world) : world_(world) {}
    uint64_t micros() const override { return offset_us_ + world_.time_us(); }
    void worldRestarted(uint64_t old_world_time_us) { offset_us_ += old_world_time_us; }

   private:
    const SimWorld& world_;
    uint64_t offset_us_ = 0;
  };
  void serve(const SimRequest& request, SimResponse& response);
  void stopOperator();
  void playGlove(const grasp::GloveRecording& recording);
  /// Ends a demonstration that plays on the glove: a held object is let go where it is.
  void stopDemonstration();
  /// Sets the pose of the object the demonstrating hand holds (or puts it down at the release).
  void moveHeldObject();
  double demonstrationTime_s() const;

  SimWorld world_;
  SimCameras cameras_;
  bool has_cameras_ = true;
  FrameStreamQueue frames_;
  std::unique_ptr<SimViewer> viewer_;
  uint64_t next_view_us_ = 0;
  bool ground_truth_ = true;
  uint32_t ground_truth_refused_ = 0;
  MonotonicClock clock_;
  SimArm arm_;
  SimGripper gripper_;
  SimGlove glove_;
  std::string store_path_;
  bool temp_store_ = false;
  std::unique_ptr<SimNvStore> store_;
  SimRandom random_;
  hal::Hal hal_;
  std::unique_ptr<fw::Firmware> owned_firmware_;
  fw::Firmware* firmware_ = nullptr;
  bool static_firmware_ = false;
  Pacer pacer_;
  std::shared_ptr<Teleoperator> operator_;
  bool operator_on_glove_ = false;  // the glove plays operator_ (not a recording or a resting hand)
  uint64_t operator_start_us_ = 0;
  std::shared_ptr<LiveHand> live_;
  bool live_on_glove_ = false;    // the glove plays live_
  std::shared_ptr<DemonstratingPerson> person_;
  bool person_on_glove_ = false;  // the glove plays person_
  uint64_t person_start_us_ = 0;
  uint64_t person_stop_us_ = 0;   // when it was stopped (if it was)
  bool person_stopped_ = false;
  int held_move_ = -1;            // the move whose object the board moves with the hand, or -1
  Eigen::Isometry3d hand_from_object_ = Eigen::Isometry3d::Identity();
};

}  // namespace apprentice::sim
