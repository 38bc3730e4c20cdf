// Watching a demonstration (thesis 5.2, fig. 5.1): while the person shows the task the robot
// records the data glove and the scene camera; afterwards it segments the glove stream into
// handlings (the hand closes on an object and opens again), recognizes each grasp (ch. 4.3),
// and looks at the table after each release, once the hand has gone back, to see which object
// moved and where it now stands. The result is a demonstration in `task learn`'s form, derived
// only from what the robot sensed.
#pragma once
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "host/grasp/handling_segmentation.h"
#include "host/grasp/recognizer.h"
#include "host/link/link_client.h"
#include "host/link/sim_client.h"
#include "host/vision/camera_calibration.h"
#include "host/vision/table_object.h"
#include "host/vision/table_perception.h"
#include "proto/grasp.pb.h"
#include "proto/sim.pb.h"
#include "proto/task.pb.h"
#include "proto/teaching.pb.h"

namespace apprentice::teaching {

struct RecordOptions {
  uint64_t seed = 1;            ///< who the simulated person is, and their variation
  double person_speed = 1.0;    ///< divides the person's durations
  /// The person's glove: a magnetic tracker's error when absent, else white noise per axis.
  std::optional<double> white_glove_noise_m;
  double frame_interval_s = 0.25;  ///< scene frames during the demonstration, firmware time
  double timeout_s = 600.0;        ///< firmware time the demonstration may take
  grasp::HandlingOptions handling;
  /// A handling across which no seen object moved this far (or turned min_turn_deg) moved
  /// nothing the robot knows: it is reported, not recorded as a move.
  double min_move_m = 0.01, min_turn_deg = 5.0;
  /// Frames tried after a release, the hand farthest from where it let go first.
  int frames_per_release = 4;
};

/// A frame of the scene camera, firmware time.
struct SeenFrame {
  uint64_t time_us = 0;
  cv::Mat image;
};

/// What the robot made of one handling.
struct ObservedHandlingResult {
  grasp::Handling handling;
  std::string grasp;             ///< recognized
  bool moved = false;            ///< an object the robot knows moved across it
  vision::PerceivedObject object;  ///< that object where it was seen after the release
  double moved_m = 0, turned_deg = 0;
  int frame = -1;                ///< index into RecordedDemonstration::frames
};

struct RecordedDemonstration {
  grasp::GloveRecording glove;       ///< 30 Hz, the whole demonstration
  /// Grabbed by the board every RecordOptions::frame_interval_s of firmware time, frames[0]
  /// before the person began, the last one after they were done.
  std::vector<SeenFrame> frames;
  uint32_t frames_dropped = 0;       ///< grabbed by the board but lost (the host fell behind)
  std::vector<vision::PerceivedObject> initial;  ///< seen in frames[0]
  std::vector<ObservedHandlingResult> handlings;
  std::vector<std::string> warnings;
  uint64_t start_us = 0, end_us = 0;  ///< the demonstration's firmware times
};

/// Checks `moves` with the simulator's person against the world as it is (nothing starts);
/// throws apprentice::Error with the person's reason.
void checkDemonstration(link::SimClient& sim, const std::vector<sim::DemonstrationMove>& moves,
                        const RecordOptions& options);

/// Has the simulated person perform `moves` on the world as it stands, recording the glove
/// and the scene camera, then observes it (observeDemonstration). The arm should be out of
/// the camera's view. Throws apprentice::Error when the simulator refuses the script, the
/// demonstration is stopped or times out, or the glove stream fails.
RecordedDemonstration recordDemonstration(link::LinkClient& link, link::SimClient& sim,
                                          const vision::CalibratedCamera& calibration,
                                          const std::vector<vision::TableObject>& models,
                                          const grasp::GraspRecognizer& recognizer,
                                          const std::vector<sim::DemonstrationMove>& moves,
                                          const RecordOptions& options = {});

/// The analysis of a recording (glove and frames filled in): the initial objects, handlings,
/// grasps, moved objects. Replaces initial, handlings and warnings.
void observeDemonstration(RecordedDemonstration& rec, const vision::CalibratedCamera& calibration,
                          const std::vector<vision::TableObject>& models,
                          const grasp::GraspRecognizer& recognizer, const RecordOptions& options = {});

/// The demonstration in `task learn`'s form: initial poses, then one move per handling that
/// moved an object (with its recognized grasp).
task::Demonstration observations(const RecordedDemonstration& rec);

/// What the recording did and saw, as DIR/recording.json holds it.
RecordingReport recordingReport(const RecordedDemonstration& rec, const std::string& dir);

/// Writes DIR/observations.json ({"demonstrations": [one]}), recording.json, glove.pb (the
/// glove recording) and frames/ (every frame as JPEG, the ones looked at also as PNG). The
/// folder appears whole or not at all (written beside it, then renamed); an existing DIR is
/// refused.
void writeRecording(const std::string& dir, const RecordedDemonstration& rec);

}  // namespace apprentice::teaching
