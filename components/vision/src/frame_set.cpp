#include "daf/vision/frame_set.hpp"

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <cmath>
#include <fstream>
#include <stdexcept>

#include <nlohmann/json.hpp>

#include "daf/formats/frame_files.hpp"

namespace daf::vision {

FrameSet load_frames(const std::string& dir, const std::string& split) {
  FrameSet f;
  for (std::size_t k = 0;; ++k) {
    const auto s = formats::frame_stem(dir, split, k);
    if (!formats::frame_complete(s)) break;
    const cv::Mat bgr = cv::imread(s + "_rgb.png", cv::IMREAD_COLOR), depth = cv::imread(s + "_depth.png", cv::IMREAD_UNCHANGED),
                  labels = cv::imread(s + "_label.png", cv::IMREAD_UNCHANGED);
    if (bgr.empty() || depth.empty() || labels.empty() || depth.type() != CV_16U || labels.type() != CV_8U)
      throw std::runtime_error(s + "_*.png: unreadable or of the wrong type");
    if (f.count == 0) {
      f.width = bgr.cols;
      f.height = bgr.rows;
    }
    if (bgr.cols != f.width || bgr.rows != f.height || depth.size() != bgr.size() || labels.size() != bgr.size())
      throw std::runtime_error(s + "_*.png: size differs from the split's first frame");
    cv::Mat rgb;
    cv::cvtColor(bgr, rgb, cv::COLOR_BGR2RGB);
    f.rgb.insert(f.rgb.end(), rgb.data, rgb.data + rgb.total() * 3);
    f.labels.insert(f.labels.end(), labels.data, labels.data + labels.total());
    for (int p = 0; p < f.width * f.height; ++p) f.depth.push_back(depth.at<std::uint16_t>(p) * 0.001f);
    ++f.count;
  }
  if (f.count == 0) throw std::runtime_error(dir + "/" + split + ": no frames (run dafctl frames first)");
  if (std::ifstream in(dir + "/frames.json"); in) {
    const auto j = nlohmann::json::parse(in, nullptr, false);
    if (j.is_object() && j.contains("camera") && j["camera"].contains("fov_deg"))
      f.fx = 0.5f * static_cast<float>(f.width) / static_cast<float>(std::tan(0.5 * j["camera"]["fov_deg"].get<double>() * M_PI / 180));
  }
  return f;
}

}  // namespace daf::vision
