// DrawLearningCurve: a line plot of one or more curves over a shared x axis, as a PNG, in the
// manner of the paper's Fig. 4 (success rate over exploration steps). Axes are labelled, the
// y range is [y_min, y_max] as given, x from 0 to the largest x. Throws std::runtime_error if
// the file cannot be written.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

namespace gw::learner {

struct CurveSeries {
  std::string label;
  std::vector<double> x, y;
  int rgb = 0x1f77b4;
};

struct PlotAxes {
  std::string title, x_label, y_label;
  double y_min = 0, y_max = 1;
  double y_reference = -1;  // a dashed horizontal line (e.g. 0.9), < y_min: none
};

void DrawLearningCurve(const std::vector<CurveSeries>& series, const PlotAxes& axes,
                       const std::filesystem::path& png_path);

}  // namespace gw::learner
