// The hypotheses evaluation strategy of section 6.3.3: choose a small set of pan-tilt
// directions to zoom on so that every object hypothesis is seen at the next zoom level, and the
// zoom factor from the laser range.
#pragma once
#include <vector>

namespace apprentice::mapping {

/// A viewing direction of the pan-tilt head: a hypothesis's direction or a zoom location.
struct ViewDirection {
  double pan_rad = 0;   ///< about the vertical, counter-clockwise positive, radians
  double tilt_rad = 0;  ///< up positive, radians
};

/// The camera's field of view (full angles).
struct FieldOfView {
  double horizontal_rad = 0;  ///< full horizontal angle, radians, in (0, pi)
  double vertical_rad = 0;    ///< full vertical angle, radians, in (0, pi)
};

/// The field of view at zoom factor `zoom` (>= 1) of a camera whose unzoomed field of view is
/// `wide`: zooming divides the focal-plane half-width, tan(fov/2), by the factor.
FieldOfView fieldOfViewAtZoom(const FieldOfView& wide, double zoom);

/// The direction of pixel (u_px, v_px) of an image of width x height pixels taken with field of
/// view `fov` while the head pointed at `head`: a pinhole model, pan and tilt offsets added to
/// the head's. u grows to the right, v downwards; (width/2, height/2) is the head's direction.
ViewDirection directionOfPixel(double u_px, double v_px, int width_px, int height_px,
                               const FieldOfView& fov, const ViewDirection& head);

/// One zoom location chosen by the greedy cover.
struct ZoomLocation {
  ViewDirection direction;        ///< where to point the head, radians
  std::vector<int> hypotheses;    ///< the hypotheses this location newly covers, ascending
};

/// Chooses zoom locations that together show every hypothesis, greedily (6.3.3): take the
/// location that shows the most hypotheses not yet covered, remove those, repeat. A hypothesis
/// counts as shown when its direction lies in the zoomed field of view `fov` shrunk by
/// `border_fraction` of its width and height on each side, so that an object around the
/// hypothesis is not cut by the image border. Candidate locations are every placement of the
/// view window whose left edge and bottom edge pass through hypotheses: any window can be slid
/// to such a placement without losing a hypothesis, so this is the thesis's per-cell search at
/// unlimited resolution. Each returned direction is the centre of the hypotheses it covers.
/// Ties go to the candidate found first (lowest pan, then lowest tilt). Pan and tilt are
/// treated as plane coordinates, which holds for the small tilts of a search at table height.
/// O(n^3) per location for n hypotheses: fine for the tens a vote matrix gives.
/// Throws Error on a non-finite hypothesis, a field of view out of (0, pi) or a border_fraction
/// outside [0, 0.5).
std::vector<ZoomLocation> greedyZoomCover(const std::vector<ViewDirection>& hypotheses,
                                          const FieldOfView& fov, double border_fraction = 0.1);

/// Zoom limits of the pan-tilt-zoom camera (5.2.1: 16x optical zoom).
inline constexpr double kMinZoom = 1.0;
inline constexpr double kMaxZoom = 16.0;

/// The zoom factor that makes an object of width object_size_m at range_m (from the laser, in
/// the direction of the hypothesis) fill image_fraction of the image width, for a camera whose
/// unzoomed horizontal field of view is wide_horizontal_rad; clamped to [kMinZoom, kMaxZoom].
/// Pinhole: the fraction is size * zoom / (2 * range * tan(wide/2)). Throws Error on a
/// non-positive or non-finite argument or a fraction above 1.
double zoomForRange(double range_m, double object_size_m, double image_fraction,
                    double wide_horizontal_rad);

}  // namespace apprentice::mapping
