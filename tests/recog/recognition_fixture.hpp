#pragma once
// An asymmetric textured object (two overlapping spheres with a random colour per vertex),
// its light field, a database trained from it, and camera frames of it rendered from the
// mesh with the ground-truth rasteriser: what the recogniser's tests run on.

#include <memory>
#include <random>
#include <vector>

#include <glm/geometric.hpp>
#include <glm/gtc/matrix_transform.hpp>

#include "../lf/mesh_support.hpp"
#include "lfr/lf/offline/mesh_rasteriser.hpp"
#include "lfr/lf/render/cpu_renderer.hpp"
#include "lfr/recog/offline/object_trainer.hpp"
#include "lfr/recog/pose/recogniser.hpp"
#include "lfr/recog/pose/view_synthesiser.hpp"

namespace lfr::testing {

inline constexpr std::uint32_t kFrameWidth = 320;
inline constexpr std::uint32_t kFrameHeight = 240;

inline lf::Mesh two_spheres() {
  lf::Mesh mesh = sphere_mesh({0.0f, 0.0f, 0.0f}, 0.04f, 3);
  append_mesh(mesh, sphere_mesh({0.035f, 0.02f, 0.0f}, 0.025f, 3));
  std::mt19937 rng(11);
  std::uniform_real_distribution<float> unit(0.15f, 1.0f);
  for (glm::vec3& c : mesh.colours) {
    c = {unit(rng), unit(rng), unit(rng)};
  }
  return mesh;
}

struct RecognitionFixture {
  MeshLightField object{two_spheres(), 2, 128};
  recog::ObjectDatabase database;
  lf::CpuRenderer renderer;
  std::unique_ptr<recog::CpuSynthesiser> synthesiser;
  lf::MeshRasteriser rasteriser;
  lf::Intrinsics k{300.0f, 300.0f, 159.5f, 119.5f, kFrameWidth, kFrameHeight};

  RecognitionFixture()
      : database(train()),
        renderer(lf::CpuRenderer::create(object.file).value()),
        rasteriser(lf::MeshRasteriser::create(object.mesh, kFrameWidth, kFrameHeight).value()) {
    synthesiser = std::make_unique<recog::CpuSynthesiser>(
        recog::CpuSynthesiser::create(renderer, std::size_t{kFrameWidth} * kFrameHeight).value());
  }

  recog::ObjectDatabase train() const {
    const recog::TrainingObject o{&object.file, "two-spheres"};
    recog::TrainOptions options;
    options.views = 42;
    options.view_size = 96;
    options.features_per_view = 100;
    return recog::train_objects(std::span(&o, 1), options).value();
  }

  // The object's centre seen at (u, v) from `distance` metres, turned by `rotation`.
  [[nodiscard]] lf::Pose pose_at(const glm::mat3& rotation, float u, float v,
                                 float distance) const {
    const glm::vec3 centre = object.file.info().centre;
    lf::Pose p;
    p.rotation = rotation;
    const glm::vec3 c((u - k.cx) / k.fx * distance, (v - k.cy) / k.fy * distance, distance);
    p.translation = c - rotation * centre;
    return p;
  }

  // The frame of the object at `pose`, and its silhouette's box.
  struct Frame {
    lf::ViewImage image{std::size_t{kFrameWidth} * kFrameHeight};
    recog::Roi roi;
  };
  [[nodiscard]] Frame frame(const lf::Pose& pose) {
    Frame f;
    rasteriser.render(k, pose, f.image.buffers()).value();
    int x0 = int(kFrameWidth), y0 = int(kFrameHeight), x1 = -1, y1 = -1;
    for (std::uint32_t y = 0; y < kFrameHeight; ++y) {
      for (std::uint32_t x = 0; x < kFrameWidth; ++x) {
        if (f.image.mask[y * kFrameWidth + x] != 0) {
          x0 = std::min(x0, int(x));
          y0 = std::min(y0, int(y));
          x1 = std::max(x1, int(x));
          y1 = std::max(y1, int(y));
        }
      }
    }
    f.roi = {x0, y0, x1 - x0 + 1, y1 - y0 + 1};
    return f;
  }
};

// The recogniser's defaults, sized for the fixture's frames.
inline recog::RecogniserConfig fixture_config() {
  recog::RecogniserConfig config;
  config.max_width = kFrameWidth;
  config.max_height = kFrameHeight;
  return config;
}

// One fixture per test program: training its database takes seconds.
inline RecognitionFixture& shared_recognition_fixture() {
  static RecognitionFixture f;
  return f;
}

inline glm::mat3 rotation_of(float deg, glm::vec3 axis) {
  return glm::mat3(glm::rotate(glm::mat4(1.0f), glm::radians(deg), glm::normalize(axis)));
}

inline double rotation_error_deg(const glm::mat3& a, const glm::mat3& b) {
  const glm::mat3 d = glm::transpose(a) * b;
  const double c = std::clamp((double(d[0][0] + d[1][1] + d[2][2]) - 1.0) / 2.0, -1.0, 1.0);
  return std::acos(c) * 180.0 / 3.14159265358979;
}

}  // namespace lfr::testing
