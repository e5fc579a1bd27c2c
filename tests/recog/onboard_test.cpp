// The onboard API end to end: a configuration file naming a database and its light field,
// Onboard::create(), frames through two workers, the class and pose in the results, every
// frame accounted for; and the errors a person sees when the files do not fit together.
#include "lfr/recog/onboard/onboard.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>

#include "lfr/platform/steady_clock.hpp"
#include "recognition_fixture.hpp"

namespace {

namespace fs = std::filesystem;
using lfr::testing::rotation_of;

struct Files {
  fs::path dir = fs::temp_directory_path() / ("lfr_onboard_" + std::to_string(::getpid()));
  Files() {
    fs::create_directories(dir);
    auto& fx = lfr::testing::shared_recognition_fixture();
    write("object.lf", fx.object.acquired->bytes);
    write("objects.lfm", lfr::recog::serialise_object_database(fx.database));
  }
  ~Files() { fs::remove_all(dir); }
  void write(const std::string& name, const std::string& bytes) const {
    std::ofstream(dir / name, std::ios::binary) << bytes;
  }
  [[nodiscard]] std::string config(const std::string& light_field,
                                   const std::string& extra = "") const {
    const std::string text = "[objects]\ndatabase = \"objects.lfm\"\nlight_fields = [\"" +
                             light_field +
                             "\"]\n[camera]\nwidth = 320\nheight = 240\nfx = 300\nfy = 300\n"
                             "cx = 159.5\ncy = 119.5\n[pipeline]\nworkers = 2\n"
                             "latency_budget_ms = 60000\n" +  // sanitizers are slow
                             extra;
    write("onboard.toml", text);
    return (dir / "onboard.toml").string();
  }
};

TEST(Onboard, RecognisesFramesFromAConfigurationFile) {
  Files files;
  auto& fx = lfr::testing::shared_recognition_fixture();
  const auto config = lfr::recog::load_onboard_config(files.config("object.lf"));
  ASSERT_TRUE(config) << config.error();
  lfr::SteadyClock clock;
  auto onboard = lfr::recog::Onboard::create(*config, clock);
  ASSERT_TRUE(onboard) << onboard.error();
  lfr::recog::Pipeline& pipeline = (*onboard)->pipeline();
  EXPECT_EQ(pipeline.thread_reports().size(), 2u);
  ASSERT_TRUE(pipeline.start());
  const lfr::lf::Pose truths[] = {
      fx.pose_at(rotation_of(30.0f, {1, 0, 0}), 130.0f, 140.0f, 0.45f),
      fx.pose_at(rotation_of(120.0f, {0, 1, 1}), 180.0f, 110.0f, 0.45f)};
  std::vector<lfr::testing::RecognitionFixture::Frame> frames;
  for (const auto& t : truths) {
    frames.push_back(fx.frame(t));
  }
  for (std::uint32_t i = 0; i < 2; ++i) {
    lfr::recog::PipelineFrame f;
    f.k = fx.k;
    f.rgb = frames[i].image.rgb;
    f.depth = frames[i].image.depth;
    f.sequence = i;
    f.captured = clock.now();
    ASSERT_TRUE(pipeline.submit(f));
  }
  pipeline.wait_idle();
  ASSERT_TRUE(pipeline.stop());
  EXPECT_TRUE(pipeline.stats().conserved());
  lfr::recog::PipelineResult r;
  int seen = 0;
  while (pipeline.poll(r)) {
    ++seen;
    ASSERT_LT(r.sequence, 2u);
    const lfr::lf::Pose& truth = truths[r.sequence];
    EXPECT_EQ(r.recognition.status, lfr::recog::RecognitionStatus::converged);
    EXPECT_EQ(r.recognition.class_id, 0);
    EXPECT_LT(glm::distance(r.recognition.pose.translation, truth.translation), 0.01f);
    EXPECT_LT(lfr::testing::rotation_error_deg(r.recognition.pose.rotation, truth.rotation), 5.0);
    EXPECT_EQ(r.degradation, lfr::recog::Degradation::full);
  }
  EXPECT_EQ(seen, 2);
}

TEST(Onboard, FilesThatDoNotFitTogetherAreRefusedWithTheReason) {
  Files files;
  lfr::SteadyClock clock;
  const auto missing = lfr::recog::load_onboard_config(files.config("nothing.lf")).value();
  const auto a = lfr::recog::Onboard::create(missing, clock);
  ASSERT_FALSE(a);
  EXPECT_NE(a.error().find("nothing.lf: "), std::string::npos) << a.error();
  // A light field that is not the one the database was trained from.
  lfr::testing::MeshLightField other(lfr::testing::sphere_mesh({0, 0, 0}, 0.05f, 2), 1, 32);
  files.write("other.lf", other.acquired->bytes);
  const auto wrong = lfr::recog::load_onboard_config(files.config("other.lf")).value();
  const auto b = lfr::recog::Onboard::create(wrong, clock);
  ASSERT_FALSE(b);
  EXPECT_NE(b.error().find("is not one the database was trained from"), std::string::npos)
      << b.error();
  // A setting the recogniser refuses (no candidate classes) is caught at create().
  const auto bad = lfr::recog::load_onboard_config(files.config("object.lf")).value();
  auto broken = bad;
  broken.recogniser.candidates = 0;
  const auto c = lfr::recog::Onboard::create(broken, clock);
  ASSERT_FALSE(c);
  EXPECT_EQ(c.error().rfind("recogniser: ", 0), 0u) << c.error();
}

}  // namespace
