#include "daf/model/loss_map_image.hpp"

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <cmath>
#include <cstdio>
#include <vector>

#include "daf/io/atomic_file.hpp"
#include "daf/model/daf_model.hpp"

namespace daf::model {

namespace {

// Image pixel of an egocentric point: forward (x) up, left (y) to the left.
cv::Point pixel(const LossMapGrid& g, double x, double y, int scale) {
  const double half = g.cells * g.resolution / 2;
  return {static_cast<int>(std::lround((half - y) / g.resolution * scale)),
          static_cast<int>(std::lround((half - x) / g.resolution * scale))};
}

// One panel: `cell_values` ([row * cells + col]) coloured, low dark, the agent drawn;
// lo and hi receive the range.
cv::Mat panel(const LossMapGrid& g, const std::vector<float>& cell_values, int scale, double& lo, double& hi) {
  const int n = g.cells;
  cv::Mat values(n, n, CV_32F);
  // Image row i is ego x from +half down, column j is ego y from +half down.
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) values.at<float>(i, j) = cell_values[static_cast<std::size_t>((n - 1 - j) * n + (n - 1 - i))];
  cv::minMaxLoc(values, &lo, &hi);
  cv::Mat grey;
  values.convertTo(grey, CV_8U, hi > lo ? 255.0 / (hi - lo) : 0.0, hi > lo ? -255.0 * lo / (hi - lo) : 0.0);
  cv::Mat big, image;
  cv::resize(grey, big, cv::Size(n * scale, n * scale), 0, 0, cv::INTER_NEAREST);
  cv::applyColorMap(big, image, cv::COLORMAP_VIRIDIS);
  const cv::Point agent = pixel(g, 0, 0, scale);
  cv::circle(image, agent, 6, cv::Scalar(255, 255, 255), cv::FILLED);
  cv::arrowedLine(image, agent, pixel(g, 0.6, 0, scale), cv::Scalar(255, 255, 255), 2);
  return image;
}

void caption(cv::Mat& image, const std::string& text) {
  cv::putText(image, text, {6, 16}, cv::FONT_HERSHEY_SIMPLEX, 0.42, cv::Scalar(255, 255, 255), 1, cv::LINE_AA);
}

}  // namespace

void write_loss_map_png(const LossMap& map, const std::string& path, const std::optional<std::array<double, 2>>& truth,
                        int scale, const Belief* belief) {
  double lo = 0, hi = 0;
  cv::Mat image = panel(map.grid, map.values, scale, lo, hi);
  for (std::size_t k = 0; k < map.minima.size(); ++k) {
    const auto& m = map.minima[k];
    cv::circle(image, pixel(map.grid, m.ego[0], m.ego[1], scale), 8, cv::Scalar(0, 0, 255), k == 0 ? cv::FILLED : 2);
  }
  auto star = [&](cv::Mat& im) {
    if (truth) cv::drawMarker(im, pixel(map.grid, (*truth)[0], (*truth)[1], scale), cv::Scalar(0, 215, 255), cv::MARKER_STAR, 18, 2);
  };
  star(image);
  char text[160];
  std::snprintf(text, sizeof text, "loss %.3g..%.3g  agent (%.2f, %.2f) yaw %.0f deg  forward up", lo, hi, map.agent.x,
                map.agent.y, map.agent.yaw * 180 / M_PI);
  caption(image, text);
  if (belief) {
    std::vector<float> root(belief->probability.size());  // bright = probable, a second lobe still visible
    for (std::size_t i = 0; i < root.size(); ++i) root[i] = std::sqrt(belief->probability[i]);
    cv::Mat right = panel(belief->grid, root, scale, lo, hi);
    cv::circle(right, pixel(belief->grid, belief->point[0], belief->point[1], scale), 9, cv::Scalar(255, 255, 255), 2);
    star(right);
    std::snprintf(text, sizeof text, "belief: max %.3g per cell, point (%.2f, %.2f) m ego", hi * hi, belief->point[0],
                  belief->point[1]);
    caption(right, text);
    cv::hconcat(image, right, image);
  }
  std::vector<unsigned char> png;
  if (!cv::imencode(".png", image, png)) throw ModelError(path + ": cannot encode the PNG");
  try {
    io::write_file_atomically(path, std::string(png.begin(), png.end()));
  } catch (const std::exception& e) {
    throw ModelError(e.what());
  }
}

}  // namespace daf::model
