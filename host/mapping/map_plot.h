// A picture of a home's map, after figs. 6.5, 6.6 and 6.8 of the thesis: the occupancy grid,
// the navigation graph (nodes and edges), door nodes, the rooms coloured and labelled, and the
// objects with the rays of their detections. Drawing only (OpenCV imgproc); writing the image
// file is the caller's.
#pragma once
#include <Eigen/Core>
#include <opencv2/core.hpp>

#include "host/mapping/home_map.h"

namespace apprentice::mapping {

/// How the map is drawn.
struct MapPlotParams {
  double pixels_per_m = 80;  ///< scale (4 pixels per 5 cm cell of the default grid), > 0
  double margin_m = 0.5;     ///< around everything drawn, >= 0
  /// A detection of an object without a triangulated position is drawn as a ray this long.
  double ray_length_m = 2.0;
  bool node_ids = false;     ///< write each node's index beside it
  int max_side_px = 8000;    ///< refuse to draw a larger image (a map spanning a town)
};

/// The drawn map and where the map frame lies in it, so that callers can draw more on top
/// (a trajectory, say).
struct MapCanvas {
  cv::Mat image;                                    ///< 8-bit BGR
  Eigen::Vector2d min_m = Eigen::Vector2d::Zero();  ///< map-frame corner at the image's bottom left
  Eigen::Vector2d max_m = Eigen::Vector2d::Zero();  ///< and at its top right, below the title
  double pixels_per_m = 80;
  int title_px = 0;                                 ///< height of the title band at the top
  /// The pixel of a map-frame point (x to the right, y up).
  cv::Point pixel(const Eigen::Vector2d& p_m) const;
};

/// Draws the map: grid cells occupied black, free white, unseen grey (a plain background when
/// the map has no grid); free space tinted with the colour of the room whose nodes it is nearest
/// to along free cells; edges grey; nodes filled with their room's colour, door nodes red and
/// larger; each room's label at its nodes' centroid; objects as a star at their triangulated
/// position with their name, and every detection as a ray from the robot's pose along its
/// bearing (to the position when known). A title line names the home and counts what is drawn.
/// Throws Error on bad parameters or when the image would exceed max_side_px.
MapCanvas drawMap(const HomeMap& map, const MapPlotParams& params = {});

}  // namespace apprentice::mapping
