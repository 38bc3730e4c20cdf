// drawMap on small maps with known answers: where map points land in the image, the grid's
// cells, rooms tinted apart at their door, door nodes red, objects and their rays, and bad
// parameters refused.
#include "host/mapping/map_plot.h"

#include <cmath>
#include <vector>

#include <gtest/gtest.h>

#include "common/error.h"

namespace apprentice::mapping {
namespace {

// Two rooms side by side, 0.05 m cells: x in [0, 4) m, y in [0, 2) m, a wall of cells at
// x = 2 m with a gap (the door) at y = 1 m; nodes at (1, 1) in "left", (2, 1) the door, (3, 1)
// in "right".
HomeMap twoRooms() {
  HomeMap m;
  m.home_id = "h";
  m.home_name = "two rooms";
  m.graph.addNode({1, 1, 0});
  m.graph.addNode({2.025, 1, 0}, true);
  m.graph.addNode({3, 1, 0});
  m.graph.addEdge(0, 1);
  m.graph.addEdge(1, 2);
  m.graph.partitionRooms({{0, "left"}, {2, "right"}});
  GridParams params;
  const int w = 80, h = 40;
  std::vector<float> cells(w * h, -2.f);  // free
  for (int j = 0; j < h; ++j)
    if (j < 15 || j >= 25) cells[j * w + 40] = 2.f;  // the wall, with a 0.5 m gap round y = 1 m
  m.grid = OccupancyGrid({0, 0}, w, h, cells, params);
  return m;
}

cv::Vec3b at(const MapCanvas& c, const Eigen::Vector2d& p) {
  const cv::Point px = c.pixel(p);
  return c.image.at<cv::Vec3b>(px.y, px.x);
}

TEST(MapPlot, MapPointsLandWhereTheScaleSays) {
  const HomeMap m = twoRooms();
  MapPlotParams p;
  p.pixels_per_m = 50;
  p.margin_m = 0.5;
  const MapCanvas c = drawMap(m, p);
  EXPECT_EQ(c.min_m, Eigen::Vector2d(-0.5, -0.5));
  EXPECT_EQ(c.max_m, Eigen::Vector2d(4.5, 2.5));
  EXPECT_EQ(c.pixel({-0.5, 2.5}), cv::Point(0, c.title_px));
  EXPECT_EQ(c.pixel({0.5, -0.5}), cv::Point(50, c.title_px + 150));
  EXPECT_EQ(c.image.cols, 400);  // 5 m at 50 pixels a metre is 250: at least 400 for the title
  EXPECT_EQ(c.image.rows, c.title_px + 150);
  EXPECT_EQ(c.image.type(), CV_8UC3);
}

TEST(MapPlot, GridRoomsAndDoorsAreDrawn) {
  const MapCanvas c = drawMap(twoRooms());
  const cv::Vec3b wall = at(c, {2.025, 0.3}), unseen = at(c, {-0.3, 1.0});
  EXPECT_EQ(wall, cv::Vec3b(0, 0, 0));
  EXPECT_EQ(unseen, cv::Vec3b(200, 200, 200));
  // Free cells away from the nodes take their room's tint; the two rooms differ, and neither
  // is white (the flood reached them round the furniture-free room).
  const cv::Vec3b left = at(c, {0.5, 0.4}), right = at(c, {3.5, 0.4});
  EXPECT_NE(left, right);
  EXPECT_NE(left, cv::Vec3b(255, 255, 255));
  EXPECT_NE(right, cv::Vec3b(255, 255, 255));
  // The colour stays on its side of the wall: the cell just right of the wall is "right"'s.
  EXPECT_EQ(at(c, {2.2, 0.2}), right);
  EXPECT_EQ(at(c, {1.8, 0.2}), left);
  EXPECT_EQ(at(c, {2.025, 1.0}), cv::Vec3b(0, 0, 230));  // the door node, red
}

TEST(MapPlot, ObjectsAndRaysWithoutAGrid) {
  HomeMap m = twoRooms();
  m.grid.reset();
  MapObject cup{"cup", {{0, {1, 1, 0}, M_PI / 2, 3.0}, {2, {3, 1, 0}, M_PI / 2, 4.0}}, {}};
  m.objects.push_back(cup);  // no position: rays of ray_length_m
  const MapCanvas c = drawMap(m);
  EXPECT_EQ(at(c, {-0.3, 1.0}), cv::Vec3b(255, 255, 255));  // no grid: plain background
  EXPECT_EQ(at(c, {1, 2.5}), cv::Vec3b(0, 170, 230));       // on the ray, 1.5 m up from node 0
  EXPECT_NEAR(c.max_m.y(), 1 + 2.0 + 0.5, 1e-9);             // the rays' ends are in the picture
}

TEST(MapPlot, BadParametersAreRefused) {
  MapPlotParams p;
  p.pixels_per_m = 0;
  EXPECT_THROW(drawMap(twoRooms(), p), Error);
  p = {};
  p.margin_m = -1;
  EXPECT_THROW(drawMap(twoRooms(), p), Error);
  p = {};
  p.max_side_px = 300;  // the map is 400 pixels wide at 80 a metre
  EXPECT_THROW(drawMap(twoRooms(), p), Error);
}

}  // namespace
}  // namespace apprentice::mapping
