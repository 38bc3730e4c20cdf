#include "host/fixture_robot/run_plot.h"

#include <algorithm>
#include <cstdio>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "common/error.h"
#include "common/files.h"

namespace apprentice::fixture_robot {

namespace {

const cv::Scalar kWhite(255, 255, 255), kBlack(0, 0, 0), kGrey(160, 160, 160), kLight(225, 225, 225);

cv::Scalar stateColour(int s) {
  static const cv::Scalar palette[8] = {{200, 80, 20},  {40, 160, 40},  {30, 30, 210}, {0, 150, 230},
                                        {160, 40, 160}, {150, 150, 0},  {80, 80, 80},  {0, 90, 160}};
  return s < 0 ? kGrey : palette[s % 8];
}

std::string num(const char* f, double v) {
  char b[64];
  std::snprintf(b, sizeof(b), f, v);
  return b;
}

void text(cv::Mat& img, const std::string& s, cv::Point p, double scale = 0.45, cv::Scalar c = kBlack) {
  cv::putText(img, s, p, cv::FONT_HERSHEY_SIMPLEX, scale, c, 1, cv::LINE_AA);
}

// A data-to-pixel mapping on a rectangle.
struct Panel {
  cv::Rect r;
  double x0, x1, y0, y1;
  cv::Point at(double x, double y) const {
    const double u = (x - x0) / (x1 - x0), v = (y - y0) / (y1 - y0);
    return {r.x + static_cast<int>(std::lround(u * r.width)), r.y + r.height - static_cast<int>(std::lround(v * r.height))};
  }
  void frame(cv::Mat& img, const std::string& title, const std::string& xl, const std::string& yl) const {
    cv::rectangle(img, r, kBlack, 1);
    text(img, title, {r.x, r.y - 8}, 0.5);
    if (!xl.empty()) {
      text(img, xl + " " + num("%.2f", x0), {r.x, r.y + r.height + 16}, 0.4);
      text(img, num("%.2f", x1), {r.x + r.width - 34, r.y + r.height + 16}, 0.4);
    }
    text(img, yl + " " + num("%.2f", y0), {r.x + 3, r.y + r.height - 5}, 0.4, kGrey);
    text(img, yl + " " + num("%.2f", y1), {r.x + 3, r.y + 14}, 0.4, kGrey);
  }
};

void drawPolyline(cv::Mat& img, const Panel& p, const std::vector<Eigen::Vector3d>& pts, int a, int b,
                  cv::Scalar c, int thick) {
  for (size_t i = 0; i + 1 < pts.size(); ++i)
    cv::line(img, p.at(pts[i][a], pts[i][b]), p.at(pts[i + 1][a], pts[i + 1][b]), c, thick, cv::LINE_AA);
}

}  // namespace

cv::Mat drawRunPlot(const RunPlotInput& in) {
  if (!in.run) throw Error("run plot: no run");
  const FixtureRun& run = *in.run;
  if (in.replay && in.replay->svm.size() != static_cast<size_t>(run.samples_size()))
    throw Error("run plot: the replay does not match the run's samples");
  cv::Mat img(1100, 1500, CV_8UC3, kWhite);
  text(img, in.title, {20, 28}, 0.65);

  const auto intended = toPoints(run.waypoints_m());
  const auto followed = toPoints(run.followed_m());
  std::vector<Eigen::Vector3d> ee;
  std::vector<int> state;
  for (int i = 0; i < run.samples_size(); ++i) {
    ee.push_back(toPoint(run.samples(i).tool_m()));
    int s = run.samples(i).state();
    if (!in.hmm_from_firmware && in.replay) s = in.replay->state[i];
    state.push_back(s);
  }
  // Equal-scale projections over the bounding box of everything drawn, plus a margin.
  Eigen::Vector3d lo = ee.front(), hi = ee.front();
  for (const std::vector<Eigen::Vector3d>* set : {static_cast<const std::vector<Eigen::Vector3d>*>(&ee), &intended, &followed})
    for (const auto& p : *set) lo = lo.cwiseMin(p), hi = hi.cwiseMax(p);
  const double span = std::max(0.05, (hi - lo).maxCoeff()) + 0.04;
  const Eigen::Vector3d mid = 0.5 * (lo + hi);
  const int axes[3][2] = {{0, 1}, {1, 2}, {0, 2}};
  const char* names[3] = {"top view (x right, y up)", "side view (y right, z up)", "side view (x right, z up)"};
  const char* an = "xyz";
  for (int v = 0; v < 3; ++v) {
    const int a = axes[v][0], b = axes[v][1];
    Panel p{{70 + v * 470, 70, 400, 400}, mid[a] - span / 2, mid[a] + span / 2, mid[b] - span / 2, mid[b] + span / 2};
    p.frame(img, names[v], std::string(1, an[a]), std::string(1, an[b]));
    drawPolyline(img, p, intended, a, b, kLight, 9);
    drawPolyline(img, p, followed, a, b, kGrey, 1);
    for (size_t i = 0; i + 1 < ee.size(); ++i)
      cv::line(img, p.at(ee[i][a], ee[i][b]), p.at(ee[i + 1][a], ee[i + 1][b]), stateColour(state[i + 1]), 2,
               cv::LINE_AA);
    cv::circle(img, p.at(ee.front()[a], ee.front()[b]), 5, kBlack, 1, cv::LINE_AA);
  }
  // Legend.
  int ly = 515;
  text(img, "thick light grey: intended path, thin grey: followed path, circle: start; path colour: most probable state" +
                std::string(in.hmm_from_firmware ? " (firmware)" : " (host replay)"),
       {70, ly}, 0.45);
  for (size_t s = 0; s < in.directions.size(); ++s) {
    const int x = 70 + static_cast<int>(s % 5) * 260, y = ly + static_cast<int>(s / 5) * 20;
    cv::rectangle(img, cv::Rect(x, y + 12, 14, 14), stateColour(static_cast<int>(s)), cv::FILLED);
    const auto& d = in.directions[s];
    text(img, "state " + std::to_string(s) + num(" (%+.2f", d.x()) + num(" %+.2f", d.y()) + num(" %+.2f)", d.z()),
         {x + 18, y + 24}, 0.4);
  }

  // Time series: SVM, HMM, k.
  const double t_end = std::max(1e-3, run.samples(run.samples_size() - 1).time_s());
  const int n_states = static_cast<int>(in.directions.size());
  auto series = [&](int row, const std::string& title, double ymax, auto value, int curves, bool dashed_lines) {
    Panel p{{70, 590 + row * 170, 1360, 130}, 0.0, t_end, 0.0, ymax};
    p.frame(img, title, "", "");
    text(img, "t (s)", {p.r.x + p.r.width + 8, p.r.y + p.r.height + 4}, 0.4);
    for (double t = 0; t <= t_end; t += 5) {
      cv::line(img, p.at(t, 0), p.at(t, ymax), kLight, 1);
      text(img, num("%.0f", t), {p.at(t, 0).x - 5, p.r.y + p.r.height + 14}, 0.35, kGrey);
    }
    for (int i = 0; i < run.segment_start_s_size(); ++i) {
      const double t = run.segment_start_s(i);
      cv::line(img, p.at(t, 0), p.at(t, ymax), kGrey, 1);
    }
    if (dashed_lines) {
      for (double level : {kReleasedK, kHoldingK}) cv::line(img, p.at(0, level), p.at(t_end, level), kGrey, 1);
    }
    for (int c = 0; c < curves; ++c) {
      for (int i = 0; i + 1 < run.samples_size(); ++i) {
        cv::line(img, p.at(run.samples(i).time_s(), value(i, c)), p.at(run.samples(i + 1).time_s(), value(i + 1, c)),
                 curves == 1 ? kBlack : stateColour(c), 2, cv::LINE_AA);
      }
    }
  };
  if (in.replay && n_states > 0) {
    series(0, "SVM state probabilities P(i | x), eq. 2.5 (host, from the hand's dead-zone directions)", 1.0,
           [&](int i, int c) { return std::clamp(in.replay->svm[i][c], 0.0, 1.0); }, n_states, false);
  } else {
    text(img, "SVM state probabilities: no model", {70, 620});
  }
  const bool fw = in.hmm_from_firmware && run.samples(0).state_probability_size() == n_states && n_states > 0;
  if (fw) {
    series(1, "HMM state probabilities p_i, eq. 2.7 (firmware telemetry)", 1.0,
           [&](int i, int c) {
             return c < run.samples(i).state_probability_size() ? double(run.samples(i).state_probability(c)) : 0.0;
           },
           n_states, false);
    series(2, "fixturing factor k = max(0.5, p_s xi) (firmware telemetry); lines at 0.6 and 0.7", 1.0,
           [&](int i, int) { return run.samples(i).k(); }, 1, true);
  } else if (in.replay && n_states > 0) {
    series(1, "HMM state probabilities p_i, eq. 2.7 (host replay; the fixture was not applied)", 1.0,
           [&](int i, int c) { return in.replay->hmm[i][c]; }, n_states, false);
    series(2, "k the fixture would have applied (host replay, not applied); lines at 0.6 and 0.7", 1.0,
           [&](int i, int) { return in.replay->k[i]; }, 1, true);
  }
  return img;
}

void writeRunPlot(const std::string& path, const RunPlotInput& in) {
  const cv::Mat img = drawRunPlot(in);
  std::vector<uchar> png;
  if (!cv::imencode(".png", img, png)) throw Error(path + ": cannot encode the plot as PNG");
  writeFileAtomic(path, std::string(png.begin(), png.end()));
}

}  // namespace apprentice::fixture_robot
