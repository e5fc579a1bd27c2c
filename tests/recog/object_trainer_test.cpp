// Training the object database from a light field: every view posed and described, the 3D
// points on the object's surface, the result independent of the thread count, the light
// field's identity recorded.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include <glm/geometric.hpp>

#include "../lf/mesh_support.hpp"
#include "lfr/recog/database/object_database.hpp"
#include "lfr/recog/offline/object_trainer.hpp"

namespace {

using lfr::recog::ObjectDatabase;
using lfr::recog::TrainingObject;
using lfr::recog::TrainOptions;

constexpr glm::vec3 kCentre{0.01f, -0.02f, 0.03f};
constexpr float kRadius = 0.05f;

// A sphere with a random colour at every vertex: blotches SIFT finds corners in, and a
// surface whose every point is known (|p - centre| = radius, up to the tessellation).
const lfr::testing::MeshLightField& blotchy_sphere() {
  static const lfr::testing::MeshLightField lf = [] {
    lfr::lf::Mesh mesh = lfr::testing::sphere_mesh(kCentre, kRadius, 4);
    std::mt19937 rng(3);
    std::uniform_real_distribution<float> unit(0.1f, 1.0f);
    for (glm::vec3& c : mesh.colours) {
      c = {unit(rng), unit(rng), unit(rng)};
    }
    return lfr::testing::MeshLightField(std::move(mesh), 2, 96);
  }();
  return lf;
}

TrainOptions small_options(unsigned threads) {
  TrainOptions o;
  o.views = 12;
  o.view_size = 96;
  o.features_per_view = 150;
  o.threads = threads;
  return o;
}

ObjectDatabase train(unsigned threads, std::string name = "blotches") {
  const TrainingObject object{&blotchy_sphere().file, std::move(name)};
  return lfr::recog::train_objects(std::span(&object, 1), small_options(threads)).value();
}

TEST(FibonacciDirections, AreUnitAndSpreadEvenly) {
  const auto dirs = lfr::recog::fibonacci_directions(200);
  ASSERT_EQ(dirs.size(), 200u);
  glm::vec3 sum(0.0f);
  float closest = 10.0f;
  for (std::size_t i = 0; i < dirs.size(); ++i) {
    EXPECT_NEAR(glm::length(dirs[i]), 1.0f, 1e-5f);
    sum += dirs[i];
    for (std::size_t j = 0; j < i; ++j) {
      closest = std::min(closest, glm::distance(dirs[i], dirs[j]));
    }
  }
  EXPECT_LT(glm::length(sum), 0.05f * 200);  // balanced around the centre
  // Evenly: the closest pair not far below the spacing of 200 equal areas (sqrt(4 pi / n)).
  EXPECT_GT(closest, 0.6f * std::sqrt(4.0f * 3.14159f / 200.0f));
}

TEST(ObjectTrainer, PosesEveryViewAndFindsFeaturesOnTheSurface) {
  const ObjectDatabase db = train(1);
  ASSERT_EQ(db.objects().size(), 1u);
  EXPECT_EQ(db.objects()[0].name, "blotches");
  EXPECT_EQ(db.objects()[0].light_field_id, blotchy_sphere().file.identity());
  ASSERT_EQ(db.views().size(), 12u);
  for (const auto& v : db.views()) {
    // Every camera looks at the object's centre from the light field's camera distance.
    const glm::vec3 c = v.pose.rotation * db.objects()[0].centre + v.pose.translation;
    EXPECT_NEAR(c.x, 0.0f, 1e-4f);
    EXPECT_NEAR(c.y, 0.0f, 1e-4f);
    EXPECT_NEAR(c.z, blotchy_sphere().file.info().camera_radius, 1e-4f);
    EXPECT_GT(v.histogram.used_count, 10);  // many colours
  }
  ASSERT_TRUE(db.has_descriptors());
  const auto& d = db.descriptors();
  EXPECT_GT(d.size(), 12u * 20u);
  std::size_t with_point = 0;
  for (std::size_t i = 0; i < d.size(); ++i) {
    if (!d.has_point(i)) {
      continue;
    }
    ++with_point;
    // On the sphere (tessellation and depth quantisation: within 3 % of its radius) ...
    EXPECT_NEAR(glm::distance(d.point3d(i), kCentre), kRadius, 0.03f * kRadius) << i;
    // ... and seen where the keypoint is, from its view.
    const auto& v = db.views()[db.find_view(d.class_of(i), d.view_id_of(i))];
    const glm::vec3 cam = v.pose.rotation * d.point3d(i) + v.pose.translation;
    // (Renderers project to edge coordinates, SIFT puts pixel centres at integers.)
    EXPECT_NEAR(v.k.fx * cam.x / cam.z + v.k.cx, d.x(i) + 0.5f, 0.05f);
    EXPECT_NEAR(v.k.fy * cam.y / cam.z + v.k.cy, d.y(i) + 0.5f, 0.05f);
  }
  EXPECT_GT(with_point, d.size() * 8 / 10);
}

TEST(ObjectTrainer, ThreadsChangeNothing) {
  const std::string one = lfr::recog::serialise_object_database(train(1));
  const std::string two = lfr::recog::serialise_object_database(train(2));
  EXPECT_EQ(one, two);
}

TEST(ObjectTrainer, NamesComeFromTheLightFieldUnlessGiven) {
  const auto& lf = blotchy_sphere().file;
  const TrainingObject unnamed{&lf, ""};
  auto db = lfr::recog::train_objects(std::span(&unnamed, 1), small_options(1));
  if (lf.info().object_name().empty()) {
    ASSERT_FALSE(db);  // no name anywhere
    EXPECT_EQ(db.error(), lfr::recog::Error::invalid_input);
  } else {
    ASSERT_TRUE(db);
    EXPECT_EQ(db->objects()[0].name, lf.info().object_name());
  }
  const TrainingObject twice[] = {{&lf, "a"}, {&lf, "a"}};
  EXPECT_FALSE(lfr::recog::train_objects(twice, small_options(1)));
}

TEST(ObjectTrainer, RefusesOptionsOutOfRange) {
  const TrainingObject object{&blotchy_sphere().file, "x"};
  for (auto change :
       {+[](TrainOptions& o) { o.views = 0; }, +[](TrainOptions& o) { o.view_size = 16; },
        +[](TrainOptions& o) { o.features_per_view = 0; },
        +[](TrainOptions& o) { o.threads = 0; }}) {
    TrainOptions o = small_options(1);
    change(o);
    auto db = lfr::recog::train_objects(std::span(&object, 1), o);
    ASSERT_FALSE(db);
    EXPECT_EQ(db.error(), lfr::recog::Error::invalid_input);
  }
  EXPECT_FALSE(lfr::recog::train_objects({}, small_options(1)));
  const TrainingObject missing{nullptr, "x"};
  EXPECT_FALSE(lfr::recog::train_objects(std::span(&missing, 1), small_options(1)));
}

TEST(ObjectTrainer, ReportsProgressUpToTheTotal) {
  const TrainingObject object{&blotchy_sphere().file, "x"};
  std::size_t last = 0;
  std::size_t total = 0;
  auto db = lfr::recog::train_objects(std::span(&object, 1), small_options(2),
                                      [&](std::size_t done, std::size_t all) {
                                        EXPECT_GE(done, last);
                                        last = done;
                                        total = all;
                                      });
  ASSERT_TRUE(db);
  EXPECT_EQ(total, 12u);
  EXPECT_EQ(last, 12u);
}

}  // namespace
