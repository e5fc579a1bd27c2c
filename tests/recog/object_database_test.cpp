// The object database (lfr train's output): what create() accepts, and its file: a round
// trip keeps everything, every truncation and every flipped bit is refused.
#include <gtest/gtest.h>

#include <cstring>
#include <random>
#include <string>
#include <vector>

#include "lfr/recog/database/object_database.hpp"
#include "lfr/recog/match/model_file.hpp"

namespace {

using lfr::recog::DatabaseObject;
using lfr::recog::DatabaseView;
using lfr::recog::Error;
using lfr::recog::ObjectDatabase;
using lfr::recog::TrainingFeature;

std::span<const std::byte> bytes_of(const std::string& s) {
  return std::as_bytes(std::span<const char>(s.data(), s.size()));
}

DatabaseView view_of(std::uint16_t class_id, std::uint16_t view_id) {
  DatabaseView v;
  v.class_id = class_id;
  v.view_id = view_id;
  v.pose = lfr::lf::Pose::look_at({0.0f, 0.0f, -0.5f}, {0.0f, 0.0f, 0.0f}, {0.0f, 1.0f, 0.0f});
  v.k = {200.0f, 200.0f, 63.5f, 63.5f, 128, 128};
  v.histogram.used_count = 2;
  v.histogram.used[0] = 3;
  v.histogram.used[1] = 40;
  v.histogram.root[3] = 0.6f;
  v.histogram.root[40] = 0.8f;
  return v;
}

struct Parts {
  std::vector<DatabaseObject> objects;
  std::vector<DatabaseView> views;
  std::vector<TrainingFeature> features;
};

// Two objects, three views each (given out of order), a few features with and without points.
Parts sample_parts() {
  Parts p;
  p.objects = {{"duck", 0x12345678u, 0.05f, {0.0f, 0.01f, 0.0f}},
               {"cup", 0x9abcdef0u, 0.08f, {0.0f, 0.0f, 0.02f}}};
  for (std::uint16_t c : {1, 0}) {
    for (std::uint16_t v : {2, 0, 1}) {
      p.views.push_back(view_of(c, v));
    }
  }
  std::mt19937 rng(5);
  std::uniform_real_distribution<float> pixel(0.0f, 127.0f);
  for (std::uint16_t c = 0; c < 2; ++c) {
    for (std::uint16_t v = 0; v < 3; ++v) {
      for (int i = 0; i < 4; ++i) {
        TrainingFeature f;
        f.class_id = c;
        f.view_id = v;
        f.keypoint = {pixel(rng), pixel(rng), 2.0f, 1.0f, 0.03f, 0, 1};
        f.descriptor.fill(static_cast<std::uint8_t>(c * 50 + v * 10 + i));
        f.has_point = i % 2 == 0;
        f.point = f.has_point ? glm::vec3(0.01f * i, -0.02f, 0.03f) : glm::vec3(0.0f);
        p.features.push_back(f);
      }
    }
  }
  return p;
}

ObjectDatabase sample_database() {
  Parts p = sample_parts();
  return ObjectDatabase::create(p.objects, p.views, p.features).value();
}

TEST(ObjectDatabase, SortsViewsByClassThenViewAndFindsThem) {
  const ObjectDatabase db = sample_database();
  ASSERT_EQ(db.views().size(), 6u);
  for (std::size_t i = 0; i < 6; ++i) {
    EXPECT_EQ(db.views()[i].class_id, i / 3);
    EXPECT_EQ(db.views()[i].view_id, i % 3);
  }
  EXPECT_EQ(db.class_views(1), (std::array<std::size_t, 2>{3, 6}));
  EXPECT_EQ(db.find_view(1, 2), 5u);
  EXPECT_EQ(db.find_view(1, 3), 6u);  // none: views().size()
  EXPECT_EQ(db.find_view(7, 0), 6u);
  EXPECT_EQ(db.find_object("cup"), 1);
  EXPECT_EQ(db.find_object("spoon"), -1);
  ASSERT_TRUE(db.has_descriptors());
  EXPECT_EQ(db.descriptors().size(), 24u);
}

TEST(ObjectDatabase, RefusesWhatCannotBeTrue) {
  const auto refused = [](const Parts& p) {
    auto db = ObjectDatabase::create(p.objects, p.views, p.features);
    return !db && db.error() == Error::invalid_input;
  };
  Parts p = sample_parts();
  EXPECT_FALSE(refused(p));
  p.objects[1].name = "duck";  // twice
  EXPECT_TRUE(refused(p));
  p = sample_parts();
  p.objects[0].name = std::string(64, 'x');  // no room for the NUL
  EXPECT_TRUE(refused(p));
  p = sample_parts();
  p.objects[0].name = "tab\there";
  EXPECT_TRUE(refused(p));
  p = sample_parts();
  p.objects[0].radius = 0.0f;
  EXPECT_TRUE(refused(p));
  p = sample_parts();
  p.views[0].pose.rotation[0] *= 2.0f;  // not a rotation
  EXPECT_TRUE(refused(p));
  p = sample_parts();
  p.views[0].pose.rotation[2] = -p.views[0].pose.rotation[2];  // a reflection
  EXPECT_TRUE(refused(p));
  p = sample_parts();
  p.views[0].pose.translation.z = -0.5f;  // the object behind the camera
  EXPECT_TRUE(refused(p));
  p = sample_parts();
  p.views[0].class_id = 2;  // no such object
  EXPECT_TRUE(refused(p));
  p = sample_parts();
  p.views[1].view_id = p.views[0].view_id;  // the same view twice
  EXPECT_TRUE(refused(p));
  p = sample_parts();
  p.features[0].view_id = 9;  // a feature of no view
  EXPECT_TRUE(refused(p));
  p = sample_parts();
  p.features[0].keypoint.x = 200.0f;  // outside its view's image
  EXPECT_TRUE(refused(p));
  p = sample_parts();
  p.views[0].k.fx = 0.0f;
  EXPECT_TRUE(refused(p));
}

TEST(ObjectDatabase, ViewsWithoutFeaturesAreAllowed) {
  Parts p = sample_parts();
  p.features.clear();
  auto db = ObjectDatabase::create(p.objects, p.views, p.features);
  ASSERT_TRUE(db);
  EXPECT_FALSE(db->has_descriptors());
  const std::string file = lfr::recog::serialise_object_database(*db);
  auto back = lfr::recog::parse_object_database(bytes_of(file));
  ASSERT_TRUE(back);
  EXPECT_FALSE(back->has_descriptors());
  EXPECT_EQ(back->views().size(), 6u);
}

TEST(ObjectDatabaseFile, RoundTripKeepsEverything) {
  const ObjectDatabase db = sample_database();
  const std::string file = lfr::recog::serialise_object_database(db);
  EXPECT_EQ(lfr::recog::model_kind(bytes_of(file)).value(), lfr::recog::ModelKind::object_database);
  auto back = lfr::recog::parse_object_database(bytes_of(file));
  ASSERT_TRUE(back) << lfr::recog::message(back.error());
  EXPECT_EQ(lfr::recog::serialise_object_database(*back), file);
  ASSERT_EQ(back->objects().size(), 2u);
  EXPECT_EQ(back->objects()[1].name, "cup");
  EXPECT_EQ(back->objects()[1].light_field_id, 0x9abcdef0u);
  EXPECT_FLOAT_EQ(back->objects()[1].radius, 0.08f);
  EXPECT_FLOAT_EQ(back->objects()[1].centre.z, 0.02f);
  for (std::size_t i = 0; i < db.views().size(); ++i) {
    const DatabaseView& a = db.views()[i];
    const DatabaseView& b = back->views()[i];
    EXPECT_EQ(a.class_id, b.class_id);
    EXPECT_EQ(a.view_id, b.view_id);
    for (int c = 0; c < 3; ++c) {
      EXPECT_EQ(a.pose.rotation[c], b.pose.rotation[c]);
    }
    EXPECT_EQ(a.pose.translation, b.pose.translation);
    EXPECT_EQ(a.k.fx, b.k.fx);
    EXPECT_EQ(a.k.width, b.k.width);
    EXPECT_EQ(a.histogram.used_count, b.histogram.used_count);
    EXPECT_EQ(a.histogram.root, b.histogram.root);
  }
  const auto& d = back->descriptors();
  ASSERT_EQ(d.size(), db.descriptors().size());
  for (std::size_t i = 0; i < d.size(); ++i) {
    EXPECT_EQ(d.has_point(i), db.descriptors().has_point(i));
    EXPECT_EQ(d.point3d(i), db.descriptors().point3d(i));
    EXPECT_EQ(std::memcmp(d.descriptor(i), db.descriptors().descriptor(i), 128), 0);
  }
}

TEST(ObjectDatabaseFile, EveryTruncationIsRefused) {
  const std::string file = lfr::recog::serialise_object_database(sample_database());
  for (std::size_t n = 0; n < file.size(); ++n) {
    auto db = lfr::recog::parse_object_database(bytes_of(file).first(n));
    ASSERT_FALSE(db) << n;
    EXPECT_EQ(db.error(), Error::bad_model_file) << n;
  }
}

TEST(ObjectDatabaseFile, EveryFlippedBitIsRefused) {
  std::string file = lfr::recog::serialise_object_database(sample_database());
  for (std::size_t i = 0; i < file.size() * 8; ++i) {
    file[i / 8] = static_cast<char>(file[i / 8] ^ (1 << (i % 8)));
    ASSERT_FALSE(lfr::recog::parse_object_database(bytes_of(file))) << "bit " << i;
    file[i / 8] = static_cast<char>(file[i / 8] ^ (1 << (i % 8)));
  }
}

TEST(ObjectDatabaseFile, OtherModelKindsAreAMismatch) {
  std::vector<lfr::recog::TrainingView> views(1);
  views[0].histogram.used_count = 1;
  views[0].histogram.used[0] = 7;
  views[0].histogram.root[7] = 1.0f;
  const std::string other = lfr::recog::serialise_views(views);
  auto db = lfr::recog::parse_object_database(bytes_of(other));
  ASSERT_FALSE(db);
  EXPECT_EQ(db.error(), Error::model_mismatch);
}

TEST(ObjectDatabaseFile, MissingFilesAreInvalidInput) {
  auto db = lfr::recog::load_object_database("/nonexistent/objects.lfm");
  ASSERT_FALSE(db);
  EXPECT_EQ(db.error(), Error::invalid_input);
}

}  // namespace
