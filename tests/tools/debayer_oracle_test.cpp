// lfr's debayering against OpenCV's bilinear demosaic on a real photograph mosaicked to
// RGGB: identical away from the one-pixel border, where the two treat the edge differently.
#include <gtest/gtest.h>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <string>
#include <vector>

#include "lfr/hal/core/debayer.hpp"
#include "lfr/testing/data_required.hpp"

namespace {

TEST(DebayerOracle, MatchesOpenCvsBilinearDemosaicInside) {
  const std::string path = std::string(LFR_DATA_DIR) + "/sift/graf1.png";
  LFR_NEED_DATA(path);
  const cv::Mat bgr = cv::imread(path, cv::IMREAD_COLOR);
  ASSERT_FALSE(bgr.empty()) << "cannot read " << path;
  const cv::Mat image = bgr(cv::Rect(0, 0, 320, 240)).clone();
  cv::Mat mosaic(image.rows, image.cols, CV_8UC1);
  for (int y = 0; y < image.rows; ++y) {
    for (int x = 0; x < image.cols; ++x) {
      const cv::Vec3b c = image.at<cv::Vec3b>(y, x);  // B G R
      const int channel = (y % 2 == 0) ? (x % 2 == 0 ? 2 : 1) : (x % 2 == 0 ? 1 : 0);
      mosaic.at<std::uint8_t>(y, x) = c[channel];
    }
  }
  cv::Mat reference;
  cv::cvtColor(mosaic, reference, cv::COLOR_BayerBG2RGB);
  std::vector<std::uint8_t> ours(320 * 240 * 3);
  ASSERT_TRUE(lfr::hal::debayer_rggb({mosaic.data, mosaic.total()}, 320, 240, 320, ours));
  int differing = 0;
  int worst = 0;
  for (int y = 1; y < 239; ++y) {
    for (int x = 1; x < 319; ++x) {
      for (int c = 0; c < 3; ++c) {
        const int d =
            std::abs(int(ours[(std::size_t(y) * 320 + std::size_t(x)) * 3 + std::size_t(c)]) -
                     int(reference.at<cv::Vec3b>(y, x)[c]));
        worst = std::max(worst, d);
        differing += d != 0 ? 1 : 0;
      }
    }
  }
  EXPECT_LE(worst, 1) << "off by more than rounding";
  EXPECT_LE(differing, 318 * 238 * 3 / 100) << "more than 1 % of values differ";
}

}  // namespace
