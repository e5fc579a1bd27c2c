// Writes valid seed inputs for the fuzz targets into the directory given as argument.
#include <algorithm>
#include <cstdio>
#include <fstream>
#include <string>
#include <vector>

#include "lfr/hal/gige/gvcp_discovery.hpp"
#include "lfr/hal/sim/tof_simulator.hpp"
#include "lfr/lf/geometry/icosphere.hpp"
#include "lfr/lf/storage/light_field_file.hpp"
#include "lfr/recog/database/object_database.hpp"
#include "lfr/recog/match/model_file.hpp"

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: lfr_fuzz_make_seeds DIR\n");
    return 2;
  }
  const std::string dir = argv[1];
  for (int level : {0, 1}) {
    lfr::lf::LightFieldInfo info;
    info.level = level;
    info.cameras = lfr::lf::icosphere_vertex_count(level);
    info.resolution = 8;
    info.max_angle = 1.0f;
    info.camera_radius = 1.0f;
    info.object_radius = 0.5f;
    info.scale = 1.0f;
    info.depth_near = 0.5f;
    info.depth_far = 1.5f;
    info.set_name("seed");
    std::vector<std::byte> colour(std::size_t{info.cameras} * 8 * 8 * 3, std::byte{0x40});
    std::vector<std::byte> depth(std::size_t{info.cameras} * 8 * 8 * 2, std::byte{0x10});
    const auto bytes = lfr::lf::serialise_light_field(info, colour, depth);
    if (!bytes) {
      return 1;
    }
    std::ofstream(dir + "/level" + std::to_string(level) + ".lf", std::ios::binary) << *bytes;
  }
  // Model files: a small forest and a few histogram views.
  std::vector<glm::vec3> features = {{0.1f, 0.2f, 0.3f}, {0.8f, 0.1f, 0.1f}, {0.2f, 0.9f, 0.4f}};
  std::vector<std::uint16_t> classes = {1, 2, 3};
  auto tree = lfr::recog::PaperTree::train(features, classes);
  if (!tree) {
    return 1;
  }
  auto forest = lfr::recog::PaperForest::create({*tree});
  if (!forest) {
    return 1;
  }
  std::ofstream(dir + "/forest.lfm", std::ios::binary) << lfr::recog::serialise_forest(*forest);
  std::vector<lfr::recog::TrainingView> views;
  for (std::uint16_t v = 0; v < 3; ++v) {
    std::vector<std::uint8_t> img(12 * 12 * 3, static_cast<std::uint8_t>(60 + 60 * v));
    auto h = lfr::recog::ColourHistogram::compute(img.data(), 12, 12, 36);
    if (!h) {
      return 1;
    }
    views.push_back({*h, v, static_cast<std::uint16_t>(30 * v)});
  }
  std::ofstream(dir + "/views.lfm", std::ios::binary) << lfr::recog::serialise_views(views);
  // A descriptor database: two classes, two views each, three features per view.
  std::vector<lfr::recog::TrainingFeature> sift;
  for (std::uint16_t c = 1; c <= 2; ++c) {
    for (std::uint16_t v = 0; v < 2; ++v) {
      for (int k = 0; k < 3; ++k) {
        lfr::recog::TrainingFeature f;
        f.class_id = c;
        f.view_id = v;
        f.yaw = static_cast<std::uint16_t>(90 * v);
        f.keypoint.x = static_cast<float>(10 * k);
        f.keypoint.y = static_cast<float>(5 * v);
        f.keypoint.sigma = 1.6f + static_cast<float>(k);
        f.descriptor.fill(static_cast<std::uint8_t>(20 * c + 7 * v + k));
        f.has_point = k == 1;
        sift.push_back(f);
      }
    }
  }
  auto database = lfr::recog::DescriptorDatabase::build(sift);
  if (!database) {
    return 1;
  }
  std::ofstream(dir + "/database.lfm", std::ios::binary)
      << lfr::recog::serialise_database(*database);
  // An object database: two objects, a view each, the features above moved into them.
  std::vector<lfr::recog::DatabaseObject> objects = {{"cube", 1u, 0.1f, {}}, {"cup", 2u, 0.2f, {}}};
  std::vector<lfr::recog::DatabaseView> object_views(2);
  for (std::uint16_t c = 0; c < 2; ++c) {
    object_views[c].class_id = c;
    object_views[c].pose.translation = {0.0f, 0.0f, 1.0f};
    object_views[c].k = {100.0f, 100.0f, 32.0f, 32.0f, 64, 64};
    object_views[c].histogram = views[c].histogram;
  }
  for (auto& f : sift) {
    f.class_id = static_cast<std::uint16_t>(f.class_id - 1);
    f.view_id = 0;
    f.yaw = 0;
  }
  auto object_database = lfr::recog::ObjectDatabase::create(objects, object_views, sift);
  if (!object_database) {
    return 1;
  }
  std::ofstream(dir + "/objects.lfm", std::ios::binary)
      << lfr::recog::serialise_object_database(*object_database);
  // An onboard configuration with every section.
  std::ofstream(dir + "/onboard.toml") << "[objects]\ndatabase = \"objects.lfm\"\n"
                                          "light_fields = [\"duck.lf\", \"spot.lf\"]\n"
                                          "[camera]\nwidth = 640\nheight = 480\nfx = 525.0\n"
                                          "fy = 525.0\ncx = 319.5\ncy = 239.5\n"
                                          "[pipeline]\nworkers = 2\ncpus = [0, 1]\n"
                                          "policy = \"fifo\"\n[pipeline.budgets]\n"
                                          "front_ms = 4.0\n[recogniser]\nlevels = [32, 64]\n";
  // A ToF frame from the simulator: a slanted plane.
  auto tof = lfr::hal::TofSimulator::create({}, 16, 12);
  if (!tof) {
    return 1;
  }
  std::vector<float> distance(16 * 12);
  for (std::size_t i = 0; i < distance.size(); ++i) {
    distance[i] = 1.0f + 0.05f * static_cast<float>(i % 16);
  }
  const std::vector<float> reflectance(distance.size(), 0.7f);
  std::vector<std::uint8_t> frame(tof->frame_bytes());
  if (!tof->synthesise(distance, reflectance, {}, frame)) {
    return 1;
  }
  std::ofstream(dir + "/frame.ltof", std::ios::binary)
      .write(reinterpret_cast<const char*>(frame.data()),
             static_cast<std::streamsize>(frame.size()));
  // A GVCP discovery acknowledge: header (DISCOVERY_ACK, 0xf8 bytes, id 0x0102), then the
  // bootstrap registers with a serial number and a user-defined name.
  std::vector<std::uint8_t> ack(lfr::hal::kGvcpDiscoveryAckBytes, 0);
  ack[3] = 0x03;
  ack[5] = 0xf8;
  ack[6] = 0x01;
  ack[7] = 0x02;
  const std::string serial = "LFR-SIM-0";
  const std::string name = "front-left";
  std::copy(serial.begin(), serial.end(), ack.begin() + 8 + 0xd8);
  std::copy(name.begin(), name.end(), ack.begin() + 8 + 0xe8);
  std::ofstream(dir + "/discovery.gvcp", std::ios::binary)
      .write(reinterpret_cast<const char*>(ack.data()), static_cast<std::streamsize>(ack.size()));
  return 0;
}
