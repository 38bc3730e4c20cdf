// Drawing a home's map: see map_plot.h.
#include "host/mapping/map_plot.h"

#include <algorithm>
#include <cmath>
#include <deque>
#include <sstream>
#include <string>
#include <vector>

#include <opencv2/imgproc.hpp>

#include "common/error.h"

namespace apprentice::mapping {
namespace {

// Room colours (BGR), distinct on white and on grey; door nodes are red, which no room uses.
const cv::Scalar kRoomColours[] = {{210, 110, 0}, {0, 140, 255}, {170, 0, 170}, {0, 160, 0},
                                   {0, 190, 210}, {160, 150, 0}, {60, 60, 170}, {200, 0, 120}};
constexpr int kRoomColourCount = sizeof kRoomColours / sizeof kRoomColours[0];
const cv::Scalar kDoorColour(0, 0, 230);
const cv::Scalar kObjectColour(0, 90, 0);

cv::Scalar roomColour(int room) {
  return room < 0 ? cv::Scalar(120, 120, 120) : kRoomColours[room % kRoomColourCount];
}

cv::Vec3b tint(const cv::Scalar& c, double amount) {
  auto mix = [&](double v) { return static_cast<uchar>(std::lround(255 * (1 - amount) + v * amount)); };
  return {mix(c[0]), mix(c[1]), mix(c[2])};
}

// Text readable on any background: a white halo under dark letters.
void label(cv::Mat& img, const std::string& text, cv::Point at, double scale, const cv::Scalar& colour) {
  cv::putText(img, text, at, cv::FONT_HERSHEY_SIMPLEX, scale, cv::Scalar(255, 255, 255), 4, cv::LINE_AA);
  cv::putText(img, text, at, cv::FONT_HERSHEY_SIMPLEX, scale, colour, 1, cv::LINE_AA);
}

// Where a detection's ray ends: at the object's position when it has one, else ray_length_m out.
Eigen::Vector2d rayEnd(const MapObject& object, const Detection& d, double length_m) {
  const Eigen::Vector2d from = d.robot_pose.position_m();
  const double a = d.robot_pose.theta_rad + d.bearing_rad;
  const Eigen::Vector2d dir(std::cos(a), std::sin(a));
  // With a position, as far as the point of the ray nearest to it: the rays of a triangulated
  // object miss it by a little, and drawing them true shows by how much.
  if (object.position_m) return from + std::max(0.2, (*object.position_m - from).dot(dir)) * dir;
  return from + length_m * dir;
}

// Every cell's room: a breadth-first flood over free cells from the cells of each room's nodes,
// so that a cell takes the room whose nodes it is nearest along free space and walls keep the
// colours apart. Door nodes flood too, but only as far as a doorway is wide, so that a room's
// colour does not spill through the door into the next room's side. kDoorCell for those, -1 for
// cells reached from no node.
constexpr int kDoorCell = -2;
std::vector<int> roomOfCells(const HomeMap& map) {
  const OccupancyGrid& grid = *map.grid;
  const NavigationGraph& g = map.graph;
  const size_t cells = static_cast<size_t>(grid.width()) * static_cast<size_t>(grid.height());
  std::vector<int> room(cells, -1), steps(cells, 0);
  if (!g.partitioned()) return room;
  const int door_steps = static_cast<int>(std::lround(0.6 / grid.resolution_m()));
  auto index = [&](int i, int j) { return static_cast<size_t>(j) * grid.width() + i; };
  std::deque<Eigen::Vector2i> queue;
  for (int n = 0; n < g.nodeCount(); ++n) {
    const Eigen::Vector2i c = grid.cellOf(g.node(n).pose.position_m());
    if (!grid.contains(c.x(), c.y()) || !grid.free(c.x(), c.y()) || room[index(c.x(), c.y())] != -1) continue;
    room[index(c.x(), c.y())] = g.node(n).door ? kDoorCell : g.roomOf(n);
    queue.push_back(c);
  }
  const int di[] = {1, -1, 0, 0}, dj[] = {0, 0, 1, -1};
  while (!queue.empty()) {
    const Eigen::Vector2i c = queue.front();
    queue.pop_front();
    const int r = room[index(c.x(), c.y())];
    const int s = steps[index(c.x(), c.y())];
    if (r == kDoorCell && s >= door_steps) continue;
    for (int k = 0; k < 4; ++k) {
      const int i = c.x() + di[k], j = c.y() + dj[k];
      if (!grid.contains(i, j) || !grid.free(i, j) || room[index(i, j)] != -1) continue;
      room[index(i, j)] = r;
      steps[index(i, j)] = s + 1;
      queue.push_back({i, j});
    }
  }
  return room;
}

}  // namespace

cv::Point MapCanvas::pixel(const Eigen::Vector2d& p_m) const {
  return {static_cast<int>(std::lround((p_m.x() - min_m.x()) * pixels_per_m)),
          title_px + static_cast<int>(std::lround((max_m.y() - p_m.y()) * pixels_per_m))};
}

MapCanvas drawMap(const HomeMap& map, const MapPlotParams& params) {
  if (!(params.pixels_per_m > 0) || !std::isfinite(params.pixels_per_m))
    throw Error("map plot: pixels_per_m must be > 0, got " + std::to_string(params.pixels_per_m));
  if (!(params.margin_m >= 0) || !(params.ray_length_m > 0))
    throw Error("map plot: margin_m must be >= 0 and ray_length_m > 0");
  const NavigationGraph& g = map.graph;

  // The extent: the grid, the nodes, the objects and their rays.
  Eigen::Vector2d lo(1e300, 1e300), hi(-1e300, -1e300);
  auto include = [&](const Eigen::Vector2d& p) { lo = lo.cwiseMin(p), hi = hi.cwiseMax(p); };
  if (map.grid && map.grid->width() > 0) {
    include(map.grid->origin_m());
    include(map.grid->origin_m() +
            map.grid->resolution_m() * Eigen::Vector2d(map.grid->width(), map.grid->height()));
  }
  for (const auto& n : g.nodes()) include(n.pose.position_m());
  for (const auto& o : map.objects) {
    if (o.position_m) include(*o.position_m);
    for (const auto& d : o.detections) {
      include(d.robot_pose.position_m());
      include(rayEnd(o, d, params.ray_length_m));
    }
  }
  if (lo.x() > hi.x()) lo = Eigen::Vector2d(-1, -1), hi = Eigen::Vector2d(1, 1);
  lo -= Eigen::Vector2d::Constant(params.margin_m);
  hi += Eigen::Vector2d::Constant(params.margin_m);

  MapCanvas canvas;
  canvas.min_m = lo;
  canvas.max_m = hi;
  canvas.pixels_per_m = params.pixels_per_m;
  canvas.title_px = 30;
  const double w_px = std::ceil((hi.x() - lo.x()) * params.pixels_per_m);
  const double h_px = std::ceil((hi.y() - lo.y()) * params.pixels_per_m);
  if (w_px > params.max_side_px || h_px + canvas.title_px > params.max_side_px) {
    std::ostringstream s;
    s << "map plot: the map spans " << hi.x() - lo.x() << " m x " << hi.y() - lo.y() << " m, over "
      << params.max_side_px << " pixels a side at " << params.pixels_per_m << " pixels per metre";
    throw Error(s.str());
  }
  const int width = std::max(400, static_cast<int>(w_px));
  const int height = static_cast<int>(h_px) + canvas.title_px;
  canvas.image = cv::Mat(height, width, CV_8UC3, cv::Scalar(255, 255, 255));
  cv::Mat& img = canvas.image;

  // The grid, pixel by pixel, free space tinted by room.
  if (map.grid && map.grid->width() > 0) {
    const OccupancyGrid& grid = *map.grid;
    const std::vector<int> room = roomOfCells(map);
    for (int v = canvas.title_px; v < height; ++v)
      for (int u = 0; u < width; ++u) {
        const Eigen::Vector2d p(lo.x() + (u + 0.5) / params.pixels_per_m,
                                hi.y() - (v - canvas.title_px + 0.5) / params.pixels_per_m);
        const Eigen::Vector2i c = grid.cellOf(p);
        cv::Vec3b colour(200, 200, 200);  // unseen
        if (grid.occupied(c.x(), c.y())) {
          colour = {0, 0, 0};
        } else if (grid.free(c.x(), c.y())) {
          const int r = room[static_cast<size_t>(c.y()) * grid.width() + c.x()];
          colour = r >= 0 ? tint(roomColour(r), 0.18)
                   : r == kDoorCell ? tint(kDoorColour, 0.08) : cv::Vec3b(255, 255, 255);
        }
        img.at<cv::Vec3b>(v, u) = colour;
      }
  }

  // Detection rays under the graph, then the graph, then the objects and the labels on top.
  for (const auto& o : map.objects)
    for (const auto& d : o.detections) {
      cv::line(img, canvas.pixel(d.robot_pose.position_m()), canvas.pixel(rayEnd(o, d, params.ray_length_m)),
               cv::Scalar(0, 170, 230), 2, cv::LINE_8);
      cv::circle(img, canvas.pixel(d.robot_pose.position_m()), 3, cv::Scalar(0, 170, 230), cv::FILLED, cv::LINE_AA);
    }
  for (const auto& e : g.edges())
    cv::line(img, canvas.pixel(g.node(e.a).pose.position_m()), canvas.pixel(g.node(e.b).pose.position_m()),
             cv::Scalar(70, 70, 70), 2, cv::LINE_AA);
  for (int n = 0; n < g.nodeCount(); ++n) {
    const auto& node = g.node(n);
    const cv::Point at = canvas.pixel(node.pose.position_m());
    if (node.door) {
      cv::circle(img, at, 9, kDoorColour, cv::FILLED, cv::LINE_AA);
      cv::circle(img, at, 9, cv::Scalar(0, 0, 0), 1, cv::LINE_AA);
    } else {
      cv::circle(img, at, 6, roomColour(g.partitioned() ? g.roomOf(n) : -1), cv::FILLED, cv::LINE_AA);
      cv::circle(img, at, 6, cv::Scalar(0, 0, 0), 1, cv::LINE_AA);
    }
    if (params.node_ids) label(img, std::to_string(n), at + cv::Point(8, -8), 0.4, cv::Scalar(0, 0, 0));
  }
  for (const auto& o : map.objects) {
    if (!o.position_m) continue;
    const cv::Point at = canvas.pixel(*o.position_m);
    cv::drawMarker(img, at, kObjectColour, cv::MARKER_STAR, 16, 2, cv::LINE_AA);
    label(img, o.name, at + cv::Point(10, 14), 0.5, kObjectColour);
  }
  if (g.partitioned())
    for (const auto& r : g.rooms()) {
      if (r.nodes.empty()) continue;
      Eigen::Vector2d c = Eigen::Vector2d::Zero();
      for (int n : r.nodes) c += g.node(n).pose.position_m();
      c /= static_cast<double>(r.nodes.size());
      const std::string text = r.label.empty() ? "(unnamed)" : r.label;
      int base = 0;
      const cv::Size size = cv::getTextSize(text, cv::FONT_HERSHEY_SIMPLEX, 0.7, 2, &base);
      const cv::Point at = canvas.pixel(c) + cv::Point(-size.width / 2, -14);
      cv::putText(img, text, at, cv::FONT_HERSHEY_SIMPLEX, 0.7, cv::Scalar(255, 255, 255), 5, cv::LINE_AA);
      cv::putText(img, text, at, cv::FONT_HERSHEY_SIMPLEX, 0.7, roomColour(r.id) * 0.7, 2, cv::LINE_AA);
    }

  // The title band.
  cv::rectangle(img, cv::Rect(0, 0, width, canvas.title_px), cv::Scalar(255, 255, 255), cv::FILLED);
  int doors = 0;
  for (const auto& n : g.nodes()) doors += n.door ? 1 : 0;
  std::ostringstream title;
  title << "home '" << map.home_id << "'";
  if (!map.home_name.empty()) title << " (" << map.home_name << ")";
  auto count = [](size_t n, const char* one, const char* many) { return std::to_string(n) + " " + (n == 1 ? one : many); };
  title << ": " << count(static_cast<size_t>(g.nodeCount()), "node", "nodes") << ", "
        << count(static_cast<size_t>(doors), "door", "doors") << ", "
        << count(g.partitioned() ? g.rooms().size() : 0, "room", "rooms") << ", "
        << count(map.objects.size(), "object", "objects");
  double scale = 0.55;  // smaller until the title fits
  int base = 0;
  while (scale > 0.3 && cv::getTextSize(title.str(), cv::FONT_HERSHEY_SIMPLEX, scale, 1, &base).width > width - 16)
    scale -= 0.05;
  cv::putText(img, title.str(), cv::Point(8, 21), cv::FONT_HERSHEY_SIMPLEX, scale, cv::Scalar(0, 0, 0), 1, cv::LINE_AA);
  return canvas;
}

}  // namespace apprentice::mapping
