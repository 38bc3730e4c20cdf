// PNG figures of the grasp evaluation, drawn with OpenCV: line plots (rate against number of
// grasp types, against grasp completion) and a confusion matrix.
#pragma once
#include <string>
#include <vector>

#include <Eigen/Dense>

namespace apprentice::grasp {

/// One curve of a line plot.
struct PlotSeries {
  std::string label;
  std::vector<double> y;
};

/// Writes a line plot of series over x with the y axis fixed to [y_min, y_max]; throws Error
/// naming the path if it cannot be written or a series does not match x.
void writeLinePlot(const std::string& path, const std::string& title, const std::string& x_label,
                   const std::string& y_label, const std::vector<double>& x,
                   const std::vector<PlotSeries>& series, double y_min, double y_max);

/// Writes a confusion matrix (rows true, columns recognized) as a shaded grid with counts.
void writeConfusionPlot(const std::string& path, const std::string& title,
                        const std::vector<std::string>& labels, const Eigen::MatrixXi& confusion);

}  // namespace apprentice::grasp
