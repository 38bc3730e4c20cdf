// A learned table object: what the robot needs to find an object on its table and say where
// it is. Thesis 5.3.1 keeps "a single file representing a set of SIFT points" per object
// together with "the pose of the object corresponding to that particular view"; 6.3.1 learns
// an object by image differencing when a person puts it in front of the camera. Here both
// meet: the object is put on the empty table at a pose the person states, the difference of
// the two images segments it, the RFCH model (ch. 3) is trained on the segment for detection,
// and every SIFT feature of the view is annotated with the point of the object's surface it
// shows, found by casting the calibrated camera's ray onto the object's solid at the known
// pose. For a planar face that is the "which facet it belongs to" of 5.3.1; storing the
// point in the object frame lets perception use features on any face, including a
// cylinder's curved wrap.
//
// Object frame: origin at the centre of the footprint on the supporting plane (the table top,
// z = support_z_m in the base frame), z up, x and y along the object's own x and y (a box's
// extents; for the simulator's objects, SceneObject's axes). A table pose (x, y, theta) places
// that frame: base_from_object = translation (x, y, support_z) * rotation theta about z.
#pragma once
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "host/vision/camera_calibration.h"
#include "host/vision/object_learning.h"
#include "host/vision/object_model.h"
#include "proto/vision.pb.h"

namespace apprentice::vision {

/// Where an object stands on the table, robot base frame.
struct TableObjectPose {
  double x_m = 0;        ///< footprint centre
  double y_m = 0;
  double theta_deg = 0;  ///< turn about base z, counter-clockwise seen from above
};

/// The object's solid, upright on the table.
struct TableObjectSolid {
  enum class Shape { kBox, kCylinder };
  Shape shape = Shape::kBox;
  double x_m = 0;  ///< box: extent along the object's x; cylinder: diameter
  double y_m = 0;  ///< box: extent along y; cylinder: unused (the diameter)
  double z_m = 0;  ///< height
};

/// One stored view at a known pose: its SIFT features and, for each, the surface point it
/// shows in the object frame.
struct StoredView {
  TableObjectPose known_pose;
  std::vector<cv::KeyPoint> keypoints;      ///< in the view's image, pixels
  cv::Mat descriptors;                      ///< CV_32F, one 128-float row per keypoint
  std::vector<cv::Point3f> object_points_m; ///< object frame, metres; parallel to keypoints
};

/// A learned table object. Description only; perception keeps no state in it.
struct TableObject {
  std::string name;
  TableObjectSolid solid;
  LearnedObject appearance;              ///< RFCH model of the first view (detection)
  std::vector<StoredView> views;    ///< at least one

  /// All views' descriptors stacked (rows in view order) and their object points.
  cv::Mat allDescriptors() const;
  std::vector<cv::Point3f> allObjectPoints() const;
};

/// Choices of learnTableObject.
struct TableLearningOptions {
  std::string descriptor_method = "6d";  ///< RFCH descriptors (descriptors.h); the project's default
  int clusters = 0;                      ///< RFCH cluster count; 0 = the descriptors' default
  uint64_t seed = 1;                     ///< K-means initialization
  double support_z_m = 0.0;              ///< height of the table top in the base frame
  ObjectLearningParams differencing;     ///< image differencing (6.3.1)
  /// The differencing mask is widened by this much before SIFT is extracted, so features on
  /// the object's outline are not lost to the mask's erosion; a feature whose ray misses the
  /// solid is dropped anyway.
  int mask_dilate_px = 4;
  /// Features whose surface point is closer than this to an edge of its face are dropped:
  /// there a small error in the stated pose or the outline moves the point to another face.
  double edge_margin_m = 0.003;
  /// Features on a face seen at a grazing angle are dropped: the cosine between the ray and
  /// the face normal must be at least this (0.26 = 75 degrees from face-on).
  double min_view_cosine = 0.26;
  /// Fewer pose-annotated features than this and the view is refused (too little texture).
  int min_features = 12;
};

/// Learns an object from two images of the calibrated camera, the empty table and the table
/// with the object standing at known_pose (the person says where: e.g. on a marked spot).
/// Returns the RFCH model of the differencing segment and one stored view. Throws Error when
/// the calibration has no base_from_camera, an image is not of the calibration's size or not
/// 8-bit colour, the images show no difference, the solid's sizes are not positive and
/// finite, the pose is not finite, or the view yields fewer than min_features features on the
/// object (saying how many).
TableObject learnTableObject(const CalibratedCamera& calibration, const cv::Mat& background_image,
                             const cv::Mat& image_with_object, const TableObjectPose& known_pose,
                             const TableObjectSolid& solid, const std::string& name,
                             const TableLearningOptions& options = {});

/// Adds a further stored view of the same object at another known pose (e.g. a cylinder
/// turned by a quarter, so features of its whole wrap are stored): the RFCH model stays the
/// first view's. Throws what learnTableObject throws.
void addTableObjectView(TableObject& object, const CalibratedCamera& calibration, const cv::Mat& background_image,
                        const cv::Mat& image_with_object, const TableObjectPose& known_pose,
                        const TableLearningOptions& options = {});

/// The surface point of `solid` standing at `pose` that the pixel shows, in the object frame,
/// or nothing when the ray misses it, meets it within edge_margin_m of a face's edge, or at a
/// grazing angle (options). Throws Error when the calibration has no base_from_camera.
std::optional<cv::Point3f> surfacePointAtPixel(const CalibratedCamera& calibration, cv::Point2d pixel,
                                               const TableObjectSolid& solid, const TableObjectPose& pose,
                                               const TableLearningOptions& options = {});

/// The file message and back. fromProto checks every field and throws Error beginning with
/// `where` and naming the field as the file names it ("size_m.z", "views[0].object_x_m").
TableObjectModel toProto(const TableObject& o);
TableObject fromProto(const TableObjectModel& m, const std::string& where);

/// Writes the object as binary protobuf (TableObjectModel), atomically.
void saveTableObject(const std::string& path, const TableObject& o);
/// Reads and checks one file; errors name the path and the field.
TableObject loadTableObject(const std::string& path);
/// Every "*.table.pb" file in `dir`, sorted by file name. Throws Error when the folder cannot
/// be read, holds none, a file is bad (naming it), or two files hold the same object name.
std::vector<TableObject> loadTableObjects(const std::string& dir);
/// The file name saveTableObject's users should give an object in a set folder.
std::string tableObjectFileName(const std::string& name);

}  // namespace apprentice::vision
