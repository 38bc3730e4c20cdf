// Where the learned objects stand on the table, from one image of a calibrated camera.
//
// Thesis 5.3.1 finds an object's pose from SIFT matches between the image and the object's
// stored view, with a RANSAC homography for each planar face; the stored view's known pose
// resolves the homography's scale. Here the camera is calibrated and the objects stand on a
// known plane, so the pose has only three unknowns (x, y, theta): every matched scene feature
// is back-projected (pixelToPlane) to the horizontal plane at the height of the surface point
// it was stored with, which gives that point's table position directly, and a rigid 2-D fit
// (rotation and translation, no scale) between the stored object-frame points and these
// table points is the pose. For a face parallel to the table this is exactly the homography
// of 5.3.1 restricted to the motions an object standing on the table can make; features on
// vertical faces and on a cylinder's wrap fit in the same way because each keeps its height.
//
// The search follows 6.3.2-6.3.3: RFCH hypotheses (ch. 3) say where to look, and SIFT
// verifies them; the hypothesis whose region gives the most RANSAC inliers wins.
#pragma once
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "host/vision/camera_calibration.h"
#include "host/vision/detector.h"
#include "host/vision/table_object.h"

namespace apprentice::vision {

/// Choices of perceiveTableObjects.
struct TablePerceptionOptions {
  DetectionParams detection;       ///< RFCH search (window 40, stride 20, Phi 0.45)
  int hypotheses = 3;              ///< RFCH hypotheses verified per object, strongest first
  /// Each hypothesis's region is widened on every side by this fraction of the object's
  /// size in the training image, so a segment that covers part of the object still holds
  /// its features.
  double roi_grow = 0.6;
  /// When no hypothesis region gives an accepted pose, the whole image is tried once: the
  /// RFCH vote can miss a partly occluded or strongly foreshortened object.
  bool whole_image_fallback = true;
  double ratio = 0.8;              ///< Lowe's ratio test of the SIFT matches
  double ransac_m = 0.004;         ///< inlier distance on the table, metres
  int ransac_iterations = 400;
  int min_inliers = 6;             ///< fewer and the object counts as not seen
  double support_z_m = 0.0;        ///< height of the table top in the base frame
  uint64_t seed = 1;               ///< RANSAC's random draws
};

/// One object found on the table.
struct PerceivedObject {
  std::string name;
  double x_m = 0, y_m = 0;   ///< footprint centre, robot base frame
  double theta_deg = 0;      ///< heading about base z, in (-180, 180]
  /// Whether theta means something: false for a cylinder whose inliers all lie on its axis
  /// or within a few millimetres of each other (its turn is then not seen).
  bool theta_defined = true;
  double score = 0;          ///< RFCH vote of the hypothesis the pose came from; 0 = whole image
  int matches = 0;           ///< ratio-test SIFT matches in the region
  int inliers = 0;           ///< of the rigid fit
  double rms_m = 0;          ///< of the inliers' table positions about the fit
  cv::Rect region;           ///< image region the features came from
};

/// The rigid 2-D motion q = R(theta) p + t that best fits pairs (least squares, 2-D Kabsch);
/// needs at least 2 pairs. Returns (t_x, t_y, theta_rad).
cv::Vec3d fitRigid2d(const std::vector<cv::Point2d>& p, const std::vector<cv::Point2d>& q);

/// Finds each object at most once (the best-supported region; a set with two copies of one
/// object needs two names). Objects not seen well enough (min_inliers) are left out, never
/// guessed. Results are in the order of `objects`. Throws Error when the calibration has no
/// base_from_camera, the image is not 8-bit colour of the calibration's size, or two objects
/// share a name.
std::vector<PerceivedObject> perceiveTableObjects(const CalibratedCamera& calibration, const cv::Mat& image,
                                                  const std::vector<TableObject>& objects,
                                                  const TablePerceptionOptions& options = {});

}  // namespace apprentice::vision
