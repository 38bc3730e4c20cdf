#include "host/mapping/zoom_cover.h"

#include <algorithm>
#include <cmath>
#include <random>
#include <set>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "common/error.h"
#include "tests/common/expect_error.h"

namespace apprentice::mapping {
namespace {

using ::testing::ElementsAre;

constexpr double kDeg = M_PI / 180;

bool shows(const ZoomLocation& z, const ViewDirection& h, const FieldOfView& fov, double border) {
  const double half_w = fov.horizontal_rad * (0.5 - border), half_h = fov.vertical_rad * (0.5 - border);
  return std::abs(h.pan_rad - z.direction.pan_rad) <= half_w + 1e-12 &&
         std::abs(h.tilt_rad - z.direction.tilt_rad) <= half_h + 1e-12;
}

// Every hypothesis is listed by exactly one location, and each location shows what it lists.
void expectCover(const std::vector<ZoomLocation>& cover, const std::vector<ViewDirection>& hyps,
                 const FieldOfView& fov, double border) {
  std::multiset<int> listed;
  for (const auto& z : cover) {
    EXPECT_FALSE(z.hypotheses.empty());
    EXPECT_TRUE(std::is_sorted(z.hypotheses.begin(), z.hypotheses.end()));
    for (int h : z.hypotheses) {
      listed.insert(h);
      EXPECT_TRUE(shows(z, hyps[h], fov, border)) << "hypothesis " << h;
    }
  }
  for (int i = 0; i < static_cast<int>(hyps.size()); ++i) EXPECT_EQ(listed.count(i), 1u) << i;
  EXPECT_EQ(listed.size(), hyps.size());
}

// The fewest locations that cover the hypotheses, by trying all sets of the canonical
// candidates (left and bottom window edges through hypotheses) of growing size.
int optimalCoverSize(const std::vector<ViewDirection>& hyps, double w, double h) {
  const int n = static_cast<int>(hyps.size());
  std::vector<unsigned> masks;
  for (const auto& l : hyps)
    for (const auto& b : hyps) {
      unsigned m = 0;
      for (int i = 0; i < n; ++i)
        if (hyps[i].pan_rad >= l.pan_rad - 1e-12 && hyps[i].pan_rad <= l.pan_rad + w + 1e-12 &&
            hyps[i].tilt_rad >= b.tilt_rad - 1e-12 && hyps[i].tilt_rad <= b.tilt_rad + h + 1e-12)
          m |= 1u << i;
      masks.push_back(m);
    }
  const unsigned all = (1u << n) - 1;
  std::vector<unsigned> reach = {0};
  for (int k = 1; k <= n; ++k) {
    std::vector<unsigned> next;
    for (unsigned r : reach)
      for (unsigned m : masks) next.push_back(r | m);
    std::sort(next.begin(), next.end());
    next.erase(std::unique(next.begin(), next.end()), next.end());
    if (std::binary_search(next.begin(), next.end(), all)) return k;
    reach = next;
  }
  return n;
}

TEST(ZoomCover, FieldOfViewShrinksWithZoom) {
  const FieldOfView wide{48 * kDeg, 36 * kDeg};
  const FieldOfView same = fieldOfViewAtZoom(wide, 1);
  EXPECT_NEAR(same.horizontal_rad, wide.horizontal_rad, 1e-12);
  const FieldOfView z4 = fieldOfViewAtZoom(wide, 4);
  EXPECT_NEAR(std::tan(z4.horizontal_rad / 2), std::tan(24 * kDeg) / 4, 1e-12);
  EXPECT_NEAR(std::tan(z4.vertical_rad / 2), std::tan(18 * kDeg) / 4, 1e-12);
  EXPECT_LT(fieldOfViewAtZoom(wide, 16).horizontal_rad, z4.horizontal_rad);
  test::expectErrorNaming([&] { fieldOfViewAtZoom(wide, 0.5); }, "zoom");
  test::expectErrorNaming([&] { fieldOfViewAtZoom({0, 1}, 2); }, "horizontal_rad");
}

TEST(ZoomCover, PixelDirectionsFollowThePinholeModel) {
  const FieldOfView fov{48 * kDeg, 36 * kDeg};
  const ViewDirection head{0.3, -0.1};
  const ViewDirection centre = directionOfPixel(320, 240, 640, 480, fov, head);
  EXPECT_NEAR(centre.pan_rad, 0.3, 1e-12);
  EXPECT_NEAR(centre.tilt_rad, -0.1, 1e-12);
  // The right edge is half the field of view clockwise (pan is counter-clockwise positive),
  // the top edge half of it up.
  EXPECT_NEAR(directionOfPixel(640, 240, 640, 480, fov, head).pan_rad, 0.3 - 24 * kDeg, 1e-12);
  EXPECT_NEAR(directionOfPixel(320, 0, 640, 480, fov, head).tilt_rad, -0.1 + 18 * kDeg, 1e-12);
  // Halfway to the edge is less than half the angle: tan, not linear.
  EXPECT_NEAR(directionOfPixel(480, 240, 640, 480, fov, head).pan_rad,
              0.3 - std::atan(std::tan(24 * kDeg) / 2), 1e-12);
  test::expectErrorNaming([&] { directionOfPixel(0, 0, 0, 480, fov, head); }, "width_px");
}

TEST(ZoomCover, ThesisExample30HypothesesInFourLocations) {
  // Fig. 6.3: 30 hypotheses of the mug at the intermediate zoom level, covered by 4 zoom
  // locations. Here: four groups of hypotheses (a bookshelf, a table, a sofa, a window sill)
  // in a 48 x 36 degree wide view; zoom 4 shows about 12.4 x 9.2 degrees.
  const FieldOfView wide{48 * kDeg, 36 * kDeg};
  const FieldOfView zoomed = fieldOfViewAtZoom(wide, 4);
  const double centres[4][2] = {{-15, 8}, {-2, -10}, {8, 0}, {20, 12}};
  std::mt19937 rng(6);
  std::uniform_real_distribution<double> spread(-3.5, 3.5);
  std::vector<ViewDirection> hyps;
  for (int i = 0; i < 30; ++i) {
    const auto& c = centres[i % 4];
    hyps.push_back({(c[0] + spread(rng)) * kDeg, (c[1] + 0.8 * spread(rng)) * kDeg});
  }
  const auto cover = greedyZoomCover(hyps, zoomed);
  EXPECT_EQ(cover.size(), 4u);
  expectCover(cover, hyps, zoomed, 0.1);
  // Greedy: the first location covers the most (the largest group, 8 of 30).
  EXPECT_EQ(cover.front().hypotheses.size(), 8u);
  for (size_t i = 1; i < cover.size(); ++i)
    EXPECT_LE(cover[i].hypotheses.size(), cover[i - 1].hypotheses.size());
}

TEST(ZoomCover, KnownAnswersOnSmallCases) {
  const FieldOfView unit{1.0, 1.0};  // with no border: a 1 x 1 window
  EXPECT_TRUE(greedyZoomCover({}, unit, 0).empty());

  const auto one = greedyZoomCover({{0.2, -0.3}}, unit, 0);
  ASSERT_EQ(one.size(), 1u);
  EXPECT_NEAR(one[0].direction.pan_rad, 0.2, 1e-12);
  EXPECT_NEAR(one[0].direction.tilt_rad, -0.3, 1e-12);

  // All in one window: one location, at the centre of their bounding box.
  const auto all = greedyZoomCover({{0, 0}, {0.9, 0.1}, {0.4, 0.95}}, unit, 0);
  ASSERT_EQ(all.size(), 1u);
  EXPECT_NEAR(all[0].direction.pan_rad, 0.45, 1e-12);
  EXPECT_NEAR(all[0].direction.tilt_rad, 0.475, 1e-12);
  EXPECT_THAT(all[0].hypotheses, ElementsAre(0, 1, 2));

  // Four in a row 0.9 apart: two windows of two.
  const std::vector<ViewDirection> row = {{0, 0}, {0.9, 0}, {1.8, 0}, {2.7, 0}};
  const auto pairs = greedyZoomCover(row, unit, 0);
  ASSERT_EQ(pairs.size(), 2u);
  EXPECT_THAT(pairs[0].hypotheses, ElementsAre(0, 1));
  EXPECT_THAT(pairs[1].hypotheses, ElementsAre(2, 3));

  // A square of four: one window when its side fits, four when it does not.
  auto square = [](double s) {
    return std::vector<ViewDirection>{{0, 0}, {s, 0}, {0, s}, {s, s}};
  };
  EXPECT_EQ(greedyZoomCover(square(0.99), unit, 0).size(), 1u);
  EXPECT_EQ(greedyZoomCover(square(1.01), unit, 0).size(), 4u);
  // The window is wider than high: a row fits where a column does not.
  const FieldOfView wide_window{1.0, 0.5};
  EXPECT_EQ(greedyZoomCover({{0, 0}, {0.8, 0}}, wide_window, 0).size(), 1u);
  EXPECT_EQ(greedyZoomCover({{0, 0}, {0, 0.8}}, wide_window, 0).size(), 2u);
}

TEST(ZoomCover, TheBorderKeepsHypothesesOffTheImageEdge) {
  const FieldOfView unit{1.0, 1.0};
  const std::vector<ViewDirection> two = {{0, 0}, {0.9, 0}};
  EXPECT_EQ(greedyZoomCover(two, unit, 0).size(), 1u);
  // With a 10 % border the usable window is 0.8 wide: the two need a location each.
  const auto bordered = greedyZoomCover(two, unit, 0.1);
  EXPECT_EQ(bordered.size(), 2u);
  expectCover(bordered, two, unit, 0.1);
}

TEST(ZoomCover, GreedyIsCloseToOptimalOnRandomSmallCases) {
  // Greedy set cover is within H(n) = 1 + 1/2 + ... + 1/n of the optimum; on scattered points
  // it is usually optimal.
  std::mt19937 rng(63);
  std::uniform_real_distribution<double> u(0, 3);
  const FieldOfView unit{1.0, 1.0};
  int optimal = 0;
  const int cases = 60;
  for (int c = 0; c < cases; ++c) {
    const int n = 3 + c % 6;
    std::vector<ViewDirection> hyps;
    for (int i = 0; i < n; ++i) hyps.push_back({u(rng), u(rng)});
    const auto cover = greedyZoomCover(hyps, unit, 0);
    expectCover(cover, hyps, unit, 0);
    const int best = optimalCoverSize(hyps, 1.0, 1.0);
    double harmonic = 0;
    for (int k = 1; k <= n; ++k) harmonic += 1.0 / k;
    EXPECT_GE(static_cast<int>(cover.size()), best) << "case " << c;
    EXPECT_LE(cover.size(), best * harmonic + 1e-9) << "case " << c;
    optimal += static_cast<int>(cover.size()) == best;
  }
  EXPECT_GE(optimal, cases * 8 / 10);
}

TEST(ZoomCover, CoverRejectsBadInput) {
  const FieldOfView unit{1.0, 1.0};
  test::expectErrorNaming([&] { greedyZoomCover({{0, 0}, {std::nan(""), 0}}, unit); }, "hypothesis 1");
  test::expectErrorNaming([&] { greedyZoomCover({{0, 0}}, {1.0, 4.0}); }, "vertical_rad");
  test::expectErrorNaming([&] { greedyZoomCover({{0, 0}}, unit, 0.5); }, "border_fraction");
}

TEST(ZoomCover, ZoomFromLaserRange) {
  const double wide = 48 * kDeg;
  // A 10 cm mug at 2 m filling half the image width: z = 2 r tan(24 deg) f / s = 8.90.
  const double z = zoomForRange(2.0, 0.10, 0.5, wide);
  EXPECT_NEAR(z, 2 * 2.0 * std::tan(24 * kDeg) * 0.5 / 0.10, 1e-12);
  EXPECT_NEAR(z, 8.904, 1e-3);
  // At that zoom the object does fill that fraction of the narrower view.
  const double fov = fieldOfViewAtZoom({wide, 36 * kDeg}, z).horizontal_rad;
  EXPECT_NEAR(0.10 / 2.0 / (2 * std::tan(fov / 2)), 0.5, 1e-12);
  // Twice as far, twice the zoom; clamped to the camera's 1x .. 16x.
  EXPECT_NEAR(zoomForRange(1.0, 0.10, 0.5, wide), z / 2, 1e-12);
  EXPECT_EQ(zoomForRange(10.0, 0.10, 0.5, wide), kMaxZoom);
  EXPECT_EQ(zoomForRange(0.2, 0.10, 0.5, wide), kMinZoom);
  test::expectErrorNaming([&] { zoomForRange(0, 0.1, 0.5, wide); }, "range_m");
  test::expectErrorNaming([&] { zoomForRange(std::nan(""), 0.1, 0.5, wide); }, "range_m");
  test::expectErrorNaming([&] { zoomForRange(2, -0.1, 0.5, wide); }, "object_size_m");
  test::expectErrorNaming([&] { zoomForRange(2, 0.1, 1.5, wide); }, "image_fraction");
  test::expectErrorNaming([&] { zoomForRange(2, 0.1, 0.5, 0); }, "wide_horizontal_rad");
}

}  // namespace
}  // namespace apprentice::mapping
