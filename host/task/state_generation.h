// State generation from several demonstrations (section 5.4.2): every observed placement of
// an object is quantized to a state whose position is absolute or relative to another,
// already placed object, and separately its orientation, chosen by minimum covariance
// (eq. 5.1), with K-means so that one object can have several valid placements (eq. 5.2).
#pragma once
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace apprentice::task {

class DemonstrationSet;  // proto, see proto/task.proto

/// An observed placement: `object` put down at (x, y, theta).
struct ObservedMove {
  std::string object;
  double x_m = 0, y_m = 0;  ///< table plane, metres
  double theta_deg = 0;     ///< about the vertical
};

/// One demonstration: moves in observed order, optional poses before the first move.
struct DemonstrationRecord {
  std::vector<ObservedMove> moves;
  std::vector<ObservedMove> initial;
};

/// A generated state (a row of Tables 5.3 and 5.6).
struct GeneratedState {
  std::string id;                       ///< "A", "B", ...
  std::string object;
  std::optional<std::string> position_relative_to;     ///< none: absolute
  std::optional<std::string> orientation_relative_to;  ///< none: absolute
  double x_m = 0, y_m = 0;  ///< absolute position, or world-frame offset from the reference
  double theta_deg = 0;     ///< absolute, or offset from the reference's orientation
  double position_variance_m2 = 0;   ///< the |cov| that chose the reference (trace, eq. 5.1)
  double orientation_variance_deg2 = 0;
  int samples = 0;          ///< placements quantized to this state
};

struct StateGenerationOptions {
  /// Clusters of one object's placements must have centroids at least this far apart, in
  /// the absolute frame and in every reference frame both could use (metres); keeps eq. 5.2
  /// from making one cluster per measurement.
  double min_cluster_distance_m = 0.10;
  int kmeans_attempts = 10;  ///< cv::kmeans restarts
  uint64_t seed = 1;         ///< for cv::theRNG before each K-means, so results repeat
};

struct StateGeneration {
  std::vector<GeneratedState> states;            ///< in label order
  std::vector<std::vector<std::string>> sequences;  ///< each demonstration as state ids
};

/// Converts and validates a demonstrations file (finite poses, named objects, non-empty).
std::vector<DemonstrationRecord> demonstrationsFromSpec(const DemonstrationSet& spec,
                                                        const std::string& where);

/// Generates states and relabels every demonstration as a state sequence. Labels are
/// handed out by step index first, then demonstration (Table 5.6's A..E). Throws Error on
/// empty input.
StateGeneration generateStates(const std::vector<DemonstrationRecord>& demos,
                               const StateGenerationOptions& options = {});

}  // namespace apprentice::task
