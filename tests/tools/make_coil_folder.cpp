// Writes a synthetic COIL-100-style folder: objN__A.png for N = 1 .. objects and A = 0, 5,
// ..., 355, each a two-coloured block on black whose colour mix turns with the yaw (as a
// turntable object shows other sides). Lets the evaluation run on a full 100-object folder
// where only part of COIL-100 is at hand.
#include <cmath>
#include <cstdio>
#include <string>

#include <opencv2/imgcodecs.hpp>

int main(int argc, char** argv) {
  if (argc != 3) {
    std::fprintf(stderr, "usage: lfr_make_coil_folder DIR OBJECTS\n");
    return 2;
  }
  const std::string dir = argv[1];
  const int objects = std::stoi(argv[2]);
  for (int n = 1; n <= objects; ++n) {
    // Two colours per object from its number, spread over the RGB cube.
    const cv::Vec3b a(static_cast<unsigned char>(40 + (n * 37) % 200),
                      static_cast<unsigned char>(40 + (n * 91) % 200),
                      static_cast<unsigned char>(40 + (n * 53) % 200));
    const cv::Vec3b b(static_cast<unsigned char>(40 + (n * 71) % 200),
                      static_cast<unsigned char>(40 + (n * 29) % 200),
                      static_cast<unsigned char>(40 + (n * 113) % 200));
    for (int yaw = 0; yaw < 360; yaw += 5) {
      cv::Mat img(32, 32, CV_8UC3, cv::Scalar(0, 0, 0));
      const double share = 0.5 + 0.4 * std::cos(yaw * 3.14159265358979 / 180.0);
      for (int y = 8; y < 24; ++y) {
        for (int x = 8; x < 24; ++x) {
          img.at<cv::Vec3b>(y, x) = (x - 8) < share * 16 ? a : b;
        }
      }
      const std::string path =
          dir + "/obj" + std::to_string(n) + "__" + std::to_string(yaw) + ".png";
      if (!cv::imwrite(path, img)) {
        std::fprintf(stderr, "cannot write %s\n", path.c_str());
        return 1;
      }
    }
  }
  return 0;
}
