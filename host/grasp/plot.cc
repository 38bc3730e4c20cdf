#include "host/grasp/plot.h"

#include <algorithm>
#include <cstdio>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "common/error.h"
#include "common/files.h"

namespace apprentice::grasp {
namespace {

const cv::Scalar kColors[] = {{200, 60, 20}, {30, 140, 30}, {20, 20, 200}, {150, 50, 150},
                              {0, 140, 200}};

void save(const std::string& path, const cv::Mat& img) {
  std::vector<uchar> png;
  if (!cv::imencode(".png", img, png)) throw Error(path + ": PNG encoding failed");
  writeFileAtomic(path, std::string(png.begin(), png.end()));
}

std::string fmt(double v, const char* f) {
  char b[32];
  std::snprintf(b, sizeof b, f, v);
  return b;
}

}  // namespace

void writeLinePlot(const std::string& path, const std::string& title, const std::string& x_label,
                   const std::string& y_label, const std::vector<double>& x,
                   const std::vector<PlotSeries>& series, double y_min, double y_max) {
  if (x.size() < 2) throw Error(path + ": a line plot needs at least two x values");
  for (const auto& s : series)
    if (s.y.size() != x.size()) throw Error(path + ": series '" + s.label + "' does not match x");
  const int w = 640, h = 440, l = 70, r = 20, t = 40, b = 60;
  cv::Mat img(h, w, CV_8UC3, cv::Scalar(255, 255, 255));
  const double x0 = *std::min_element(x.begin(), x.end()), x1 = *std::max_element(x.begin(), x.end());
  auto px = [&](double v) { return l + static_cast<int>((v - x0) / (x1 - x0) * (w - l - r)); };
  auto py = [&](double v) {
    return h - b - static_cast<int>((std::clamp(v, y_min, y_max) - y_min) / (y_max - y_min) * (h - t - b));
  };
  cv::rectangle(img, {l, t}, {w - r, h - b}, {0, 0, 0}, 1);
  for (int i = 0; i <= 5; ++i) {
    const double v = y_min + (y_max - y_min) * i / 5;
    cv::line(img, {l, py(v)}, {w - r, py(v)}, {220, 220, 220}, 1);
    cv::putText(img, fmt(v, "%.2f"), {8, py(v) + 5}, cv::FONT_HERSHEY_SIMPLEX, 0.45, {0, 0, 0}, 1);
  }
  for (double v : x) {
    cv::line(img, {px(v), h - b}, {px(v), h - b + 5}, {0, 0, 0}, 1);
    cv::putText(img, fmt(v, "%g"), {px(v) - 10, h - b + 20}, cv::FONT_HERSHEY_SIMPLEX, 0.45,
                {0, 0, 0}, 1);
  }
  cv::putText(img, title, {l, 25}, cv::FONT_HERSHEY_SIMPLEX, 0.6, {0, 0, 0}, 1);
  cv::putText(img, x_label, {w / 2 - 60, h - 15}, cv::FONT_HERSHEY_SIMPLEX, 0.5, {0, 0, 0}, 1);
  cv::putText(img, y_label, {8, t - 8}, cv::FONT_HERSHEY_SIMPLEX, 0.45, {0, 0, 0}, 1);
  for (size_t s = 0; s < series.size(); ++s) {
    const cv::Scalar c = kColors[s % 5];
    for (size_t i = 0; i + 1 < x.size(); ++i)
      cv::line(img, {px(x[i]), py(series[s].y[i])}, {px(x[i + 1]), py(series[s].y[i + 1])}, c, 2,
               cv::LINE_AA);
    for (size_t i = 0; i < x.size(); ++i) cv::circle(img, {px(x[i]), py(series[s].y[i])}, 3, c, -1);
    const int ly = h - b - 20 - 20 * static_cast<int>(s);
    cv::line(img, {w - r - 170, ly}, {w - r - 145, ly}, c, 2);
    cv::putText(img, series[s].label, {w - r - 140, ly + 5}, cv::FONT_HERSHEY_SIMPLEX, 0.45, c, 1);
  }
  save(path, img);
}

void writeConfusionPlot(const std::string& path, const std::string& title,
                        const std::vector<std::string>& labels, const Eigen::MatrixXi& m) {
  const int n = static_cast<int>(labels.size());
  if (m.rows() != n || m.cols() != n) throw Error(path + ": confusion matrix does not match labels");
  const int cell = 44, l = 160, t = 60;
  cv::Mat img(t + n * cell + 150, l + n * cell + 20, CV_8UC3, cv::Scalar(255, 255, 255));
  cv::putText(img, title, {10, 25}, cv::FONT_HERSHEY_SIMPLEX, 0.6, {0, 0, 0}, 1);
  cv::putText(img, "rows: true grasp, columns: recognized", {10, 48}, cv::FONT_HERSHEY_SIMPLEX,
              0.45, {0, 0, 0}, 1);
  for (int i = 0; i < n; ++i) {
    const int row_sum = std::max(1, m.row(i).sum());
    cv::putText(img, labels[static_cast<size_t>(i)], {5, t + i * cell + cell / 2 + 5},
                cv::FONT_HERSHEY_SIMPLEX, 0.42, {0, 0, 0}, 1);
    for (int j = 0; j < n; ++j) {
      const double share = static_cast<double>(m(i, j)) / row_sum;
      const int shade = 255 - static_cast<int>(200 * share);
      const cv::Rect rc(l + j * cell, t + i * cell, cell, cell);
      cv::rectangle(img, rc, cv::Scalar(255, shade, shade), -1);
      cv::rectangle(img, rc, {160, 160, 160}, 1);
      if (m(i, j) > 0)
        cv::putText(img, std::to_string(m(i, j)), {rc.x + 10, rc.y + 28}, cv::FONT_HERSHEY_SIMPLEX,
                    0.5, share > 0.5 ? cv::Scalar(255, 255, 255) : cv::Scalar(0, 0, 0), 1);
    }
  }
  // Column labels, written downwards under the grid.
  for (int j = 0; j < n; ++j) {
    cv::Mat text(cell, 150, CV_8UC3, cv::Scalar(255, 255, 255));
    cv::putText(text, labels[static_cast<size_t>(j)], {2, 28}, cv::FONT_HERSHEY_SIMPLEX, 0.42,
                {0, 0, 0}, 1);
    cv::Mat rotated;
    cv::rotate(text, rotated, cv::ROTATE_90_CLOCKWISE);
    rotated.copyTo(img(cv::Rect(l + j * cell, t + n * cell, cell, 150)));
  }
  save(path, img);
}

}  // namespace apprentice::grasp
