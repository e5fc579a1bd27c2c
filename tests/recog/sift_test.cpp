// lfr's SIFT: known answers on synthetic blobs, invariance to rotation and scale, the
// scalar twin, the keypoint budget and the mask. The reference images (Lowe's keypoints,
// the graffiti pair) are checked through `lfr eval sift` in tests/tools.
#include "lfr/recog/sift/sift.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>
#include <vector>

namespace {

using lfr::recog::Descriptor;
using lfr::recog::GreyView;
using lfr::recog::Keypoint;
using lfr::recog::Sift;
using lfr::recog::SiftOptions;

struct Image {
  std::uint32_t width = 0;
  std::uint32_t height = 0;
  std::vector<float> pixels;

  [[nodiscard]] GreyView<float> view() const { return {pixels.data(), width, height, width}; }
  [[nodiscard]] float at(int x, int y) const {
    x = std::clamp(x, 0, int(width) - 1);
    y = std::clamp(y, 0, int(height) - 1);
    return pixels[std::size_t(y) * width + std::size_t(x)];
  }
  [[nodiscard]] float bilinear(float x, float y) const {
    const int x0 = int(std::floor(x));
    const int y0 = int(std::floor(y));
    const float fx = x - float(x0);
    const float fy = y - float(y0);
    return (1 - fy) * ((1 - fx) * at(x0, y0) + fx * at(x0 + 1, y0)) +
           fy * ((1 - fx) * at(x0, y0 + 1) + fx * at(x0 + 1, y0 + 1));
  }
};

// A smooth texture: Gaussian blobs of random size, place and sign on mid grey, evaluated
// analytically so that transformed copies are exact (no resampling of a raster).
struct Blob {
  float x, y, sigma, amplitude;
};

std::vector<Blob> random_blobs(int n, float width, float height, std::uint32_t seed,
                               float min_sigma = 1.5f, float max_sigma = 6.0f) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> ux(0.0f, width);
  std::uniform_real_distribution<float> uy(0.0f, height);
  std::uniform_real_distribution<float> us(min_sigma, max_sigma);
  std::uniform_real_distribution<float> ua(-0.35f, 0.35f);
  std::vector<Blob> blobs;
  for (int i = 0; i < n; ++i) {
    blobs.push_back({ux(rng), uy(rng), us(rng), ua(rng)});
  }
  return blobs;
}

// The blobs seen through x_image = s R(angle) x_texture + t, i.e. pixel (u, v) shows the
// texture at R(-angle) ((u, v) - t) / s; blobs scale with the image.
Image render(const std::vector<Blob>& blobs, std::uint32_t width, std::uint32_t height,
             float scale = 1.0f, float angle = 0.0f, float tx = 0.0f, float ty = 0.0f) {
  Image img{width, height, std::vector<float>(std::size_t(width) * height, 0.5f)};
  const float c = std::cos(angle);
  const float s = std::sin(angle);
  for (const Blob& b : blobs) {
    const float bx = scale * (c * b.x - s * b.y) + tx;
    const float by = scale * (s * b.x + c * b.y) + ty;
    const float sigma = scale * b.sigma;
    const int r = int(std::ceil(4 * sigma));
    for (int y = std::max(0, int(by) - r); y <= std::min(int(height) - 1, int(by) + r); ++y) {
      for (int x = std::max(0, int(bx) - r); x <= std::min(int(width) - 1, int(bx) + r); ++x) {
        const float d2 = (float(x) - bx) * (float(x) - bx) + (float(y) - by) * (float(y) - by);
        img.pixels[std::size_t(y) * width + std::size_t(x)] +=
            b.amplitude * std::exp(-0.5f * d2 / (sigma * sigma));
      }
    }
  }
  for (float& p : img.pixels) {
    p = std::clamp(p, 0.0f, 1.0f);
  }
  return img;
}

struct Result {
  std::vector<Keypoint> keypoints;
  std::vector<Descriptor> descriptors;
  lfr::recog::SiftStats stats;
};

Result extract(const Image& img, const SiftOptions& options = {}, std::size_t capacity = 4000,
               GreyView<std::uint8_t> mask = {}) {
  auto sift = Sift::create(img.width, img.height, capacity, options).value();
  const auto stats = sift.extract(img.view(), mask).value();
  return {{sift.keypoints().begin(), sift.keypoints().end()},
          {sift.descriptors().begin(), sift.descriptors().end()},
          stats};
}

float descriptor_distance(const Descriptor& a, const Descriptor& b) {
  float sum = 0.0f;
  for (std::size_t i = 0; i < a.size(); ++i) {
    const float d = float(a[i]) - float(b[i]);
    sum += d * d;
  }
  return std::sqrt(sum);
}

float angle_difference(float a, float b) {
  float d = std::fmod(std::fabs(a - b), 2.0f * std::numbers::pi_v<float>);
  return std::min(d, 2.0f * std::numbers::pi_v<float> - d);
}

TEST(Sift, CreateRefusesNonsense) {
  EXPECT_EQ(Sift::create(0, 10, 10).error(), lfr::recog::Error::invalid_input);
  EXPECT_EQ(Sift::create(64, 64, 0).error(), lfr::recog::Error::invalid_input);
  EXPECT_EQ(Sift::create(8, 8, 10).error(), lfr::recog::Error::invalid_input);  // no octave
  SiftOptions bad;
  bad.levels_per_octave = 0;
  EXPECT_FALSE(Sift::create(64, 64, 10, bad));
  bad = {};
  bad.edge_threshold = 1.0f;
  EXPECT_FALSE(Sift::create(64, 64, 10, bad));
  bad = {};
  bad.input_blur = 2.0f;  // more than sigma: no level 0 could be made
  EXPECT_FALSE(Sift::create(64, 64, 10, bad));
  bad = {};
  bad.threads = 0;
  EXPECT_FALSE(Sift::create(64, 64, 10, bad));
  bad.threads = 65;
  EXPECT_FALSE(Sift::create(64, 64, 10, bad));
}

TEST(Sift, ExtractRefusesWrongSizes) {
  auto sift = Sift::create(64, 48, 100).value();
  std::vector<std::uint8_t> big(100 * 100, 128);
  EXPECT_EQ(sift.extract(GreyView<std::uint8_t>{big.data(), 100, 40, 100}).error(),
            lfr::recog::Error::invalid_input);
  EXPECT_FALSE(sift.extract(GreyView<std::uint8_t>{nullptr, 64, 48, 64}));
  EXPECT_FALSE(sift.extract(GreyView<std::uint8_t>{big.data(), 64, 48, 32}));  // stride
  const GreyView<std::uint8_t> image{big.data(), 64, 48, 64};
  EXPECT_FALSE(sift.extract(image, GreyView<std::uint8_t>{big.data(), 64, 40, 64}));  // mask
  // A flat image is fine and has no keypoints.
  const auto stats = sift.extract(image).value();
  EXPECT_EQ(stats.keypoints, 0u);
  EXPECT_FALSE(stats.truncated);
}

TEST(Sift, FindsABlobAtItsPositionAndScale) {
  // A Gaussian blob's scale-normalised Laplacian peaks where the filter's sigma equals the
  // blob's; the DoG approximates it, so the keypoint's scale is the blob's sigma.
  for (const float sigma : {3.0f, 5.0f, 8.0f}) {
    const std::vector<Blob> blob = {{40.3f, 35.7f, sigma, 0.4f}};
    const Image img = render(blob, 96, 80);
    const Result r = extract(img);
    ASSERT_GE(r.keypoints.size(), 1u) << sigma;
    const Keypoint& k = r.keypoints[0];  // the strongest
    EXPECT_NEAR(k.x, 40.3f, 0.25f) << sigma;
    EXPECT_NEAR(k.y, 35.7f, 0.25f) << sigma;
    EXPECT_NEAR(k.sigma, sigma, 0.15f * sigma) << sigma;
  }
}

TEST(Sift, SmallBlobsNeedTheUpsampledOctave) {
  // Off the pixel grid: a blob centred exactly between upsampled pixels has four equal
  // DoG maxima, and refinement (as OpenCV's) oscillates between them and gives up.
  const std::vector<Blob> blob = {{30.3f, 29.6f, 1.1f, 0.5f}};
  const Image img = render(blob, 64, 64);
  const Result trimmed = extract(img);
  const auto near = [](const Result& r) {
    return std::any_of(r.keypoints.begin(), r.keypoints.end(), [](const Keypoint& k) {
      return std::hypot(k.x - 30.3f, k.y - 29.6f) < 0.5f && k.sigma < 1.6f;
    });
  };
  EXPECT_FALSE(near(trimmed));
  for (const auto doubling : {lfr::recog::Doubling::bilinear, lfr::recog::Doubling::lowe}) {
    SiftOptions up;
    up.upsample = true;
    up.doubling = doubling;
    const Result full = extract(img, up);
    ASSERT_TRUE(near(full));
    const auto k = std::find_if(full.keypoints.begin(), full.keypoints.end(),
                                [](const Keypoint& kp) { return kp.sigma < 1.6f; });
    EXPECT_EQ(k->octave, -1);
    EXPECT_NEAR(k->sigma, 1.1f, 0.2f);
  }
}

TEST(Sift, OrientationFollowsTheGradient) {
  // A blob on a gentle linear ramp: the ramp leaves the DoG (and so the keypoint) unchanged
  // but adds its gradient to every pixel, so the orientation histogram peaks in the ramp's
  // direction: angle 0 is +x, pi/2 is +y (down the image).
  for (const float angle : {0.0f, std::numbers::pi_v<float> / 2, 2.0f, 4.0f}) {
    Image img = render({{32.0f, 32.0f, 4.0f, 0.25f}}, 64, 64);
    for (std::uint32_t y = 0; y < 64; ++y) {
      for (std::uint32_t x = 0; x < 64; ++x) {
        img.pixels[y * 64 + x] +=
            0.008f * ((float(x) - 32.0f) * std::cos(angle) + (float(y) - 32.0f) * std::sin(angle));
      }
    }
    const Result r = extract(img);
    bool seen = false;
    for (const Keypoint& k : r.keypoints) {
      if (std::hypot(k.x - 32.0f, k.y - 32.0f) < 1.0f) {
        seen = seen || angle_difference(k.orientation, angle) < 0.1f;
      }
    }
    EXPECT_TRUE(seen) << angle;
  }
}

// For every keypoint of `a` (mapped by x' = s R x + t) away from the border, the nearest
// keypoint of `b` with agreeing scale and orientation; returns the share found and, among
// them, the share whose descriptor is nearest to the right one among all of b's.
struct Repeat {
  double repeated = 0.0;
  double matched = 0.0;
  std::size_t considered = 0;
};

Repeat repeatability(const Result& a, const Result& b, std::uint32_t w, std::uint32_t h, float s,
                     float angle, float tx, float ty, float pos_tol) {
  const float c = std::cos(angle);
  const float sn = std::sin(angle);
  std::size_t considered = 0;
  std::size_t found = 0;
  std::size_t matched = 0;
  for (std::size_t i = 0; i < a.keypoints.size(); ++i) {
    const Keypoint& k = a.keypoints[i];
    const float x = s * (c * k.x - sn * k.y) + tx;
    const float y = s * (sn * k.x + c * k.y) + ty;
    const float margin = 6.0f * k.sigma * s + 8.0f;
    // Scales below the first octave's (1.6 px) cannot be found in a shrunk copy.
    if (x < margin || y < margin || x > float(w) - margin || y > float(h) - margin ||
        k.sigma * s < 2.0f) {
      continue;
    }
    ++considered;
    std::size_t best = b.keypoints.size();
    for (std::size_t j = 0; j < b.keypoints.size(); ++j) {
      const Keypoint& q = b.keypoints[j];
      if (std::hypot(q.x - x, q.y - y) <= std::max(pos_tol, 0.25f * k.sigma * s) &&
          std::fabs(std::log2(q.sigma / (k.sigma * s))) < 0.25f &&
          angle_difference(q.orientation, k.orientation + angle) < 0.25f) {
        best = j;
        break;
      }
    }
    if (best == b.keypoints.size()) {
      continue;
    }
    ++found;
    std::size_t nearest = 0;
    float nearest_d = 1e30f;
    for (std::size_t j = 0; j < b.descriptors.size(); ++j) {
      const float d = descriptor_distance(a.descriptors[i], b.descriptors[j]);
      if (d < nearest_d) {
        nearest_d = d;
        nearest = j;
      }
    }
    const Keypoint& n = b.keypoints[nearest];
    matched += std::hypot(n.x - x, n.y - y) <= pos_tol ? 1 : 0;
  }
  Repeat r;
  r.considered = considered;
  r.repeated = considered == 0 ? 0.0 : double(found) / double(considered);
  r.matched = found == 0 ? 0.0 : double(matched) / double(found);
  return r;
}

TEST(Sift, RotatedCopiesKeepTheirKeypointsAndDescriptors) {
  const auto blobs = random_blobs(120, 160.0f, 160.0f, 7);
  const Image base = render(blobs, 200, 200, 1.0f, 0.0f, 20.0f, 20.0f);
  const Result a = extract(base);
  ASSERT_GT(a.keypoints.size(), 60u);
  for (const float degrees : {90.0f, 30.0f, 135.0f}) {
    const float angle = degrees * std::numbers::pi_v<float> / 180.0f;
    // Rotation about the image centre (100, 100): x' = R (x - c) + c.
    const float c = std::cos(angle);
    const float s = std::sin(angle);
    const float tx = 100.0f - (c * 100.0f - s * 100.0f);
    const float ty = 100.0f - (s * 100.0f + c * 100.0f);
    const Image rotated = render(blobs, 200, 200, 1.0f, angle, c * 20.0f - s * 20.0f + tx,
                                 s * 20.0f + c * 20.0f + ty);
    const Result b = extract(rotated);
    const Repeat r = repeatability(a, b, 200, 200, 1.0f, angle, tx, ty, 1.0f);
    EXPECT_GT(r.considered, 30u) << degrees;
    EXPECT_GE(r.repeated, 0.75) << degrees;
    EXPECT_GE(r.matched, 0.9) << degrees;
  }
}

TEST(Sift, ScaledCopiesKeepTheirKeypointsAndDescriptors) {
  // Blobs large enough to survive halving. Scales between the sampled levels (1.5 is
  // 2^0.58) repeat less often than octaves, as for any SIFT; the tolerances say how much.
  const auto blobs = random_blobs(200, 260.0f, 260.0f, 11, 3.0f, 9.0f);
  const Image base = render(blobs, 300, 300, 1.0f, 0.0f, 20.0f, 20.0f);
  const Result a = extract(base);
  struct Case {
    float scale;
    double repeated;
  };
  for (const Case c : {Case{0.5f, 0.7}, Case{0.7f, 0.6}, Case{1.5f, 0.55}, Case{2.0f, 0.7}}) {
    const auto size = std::uint32_t(std::lround(300.0f * c.scale));
    const Image scaled = render(blobs, size, size, c.scale, 0.0f, 20.0f * c.scale, 20.0f * c.scale);
    const Result b = extract(scaled);
    const Repeat r = repeatability(a, b, size, size, c.scale, 0.0f, 0.0f, 0.0f, 1.0f);
    EXPECT_GT(r.considered, 30u) << c.scale;
    EXPECT_GE(r.repeated, c.repeated) << c.scale;
    EXPECT_GE(r.matched, 0.85) << c.scale;
  }
}

TEST(Sift, VectorPathEqualsScalarTwin) {
  const auto blobs = random_blobs(150, 240.0f, 180.0f, 3);
  const Image img = render(blobs, 240, 180);
  for (const bool upsample : {false, true}) {
    SiftOptions fast;
    fast.upsample = upsample;
    SiftOptions slow = fast;
    slow.simd = false;
    const Result a = extract(img, fast);
    const Result b = extract(img, slow);
    ASSERT_GT(a.keypoints.size(), 50u);
    // Rounding differs only in the order of sums (and FMA where the target contracts), so
    // a keypoint at the contrast threshold may flip; allow a few.
    const std::size_t n = std::min(a.keypoints.size(), b.keypoints.size());
    EXPECT_LE(std::max(a.keypoints.size(), b.keypoints.size()) - n, n / 100 + 1);
    std::size_t same = 0;
    for (std::size_t i = 0; i < a.keypoints.size(); ++i) {
      for (std::size_t j = 0; j < b.keypoints.size(); ++j) {
        const Keypoint& p = a.keypoints[i];
        const Keypoint& q = b.keypoints[j];
        if (std::fabs(p.x - q.x) < 1e-3f && std::fabs(p.y - q.y) < 1e-3f &&
            std::fabs(p.sigma - q.sigma) < 1e-3f &&
            angle_difference(p.orientation, q.orientation) < 1e-3f) {
          int worst = 0;
          for (std::size_t k = 0; k < 128; ++k) {
            worst = std::max(worst, std::abs(int(a.descriptors[i][k]) - int(b.descriptors[j][k])));
          }
          EXPECT_LE(worst, 1);
          ++same;
          break;
        }
      }
    }
    EXPECT_GE(same, n - n / 100 - 1) << upsample;
  }
}

TEST(Sift, ThreadsChangeNothing) {
  const auto blobs = random_blobs(200, 240.0f, 180.0f, 11);
  const Image img = render(blobs, 240, 180);
  std::vector<std::uint8_t> mask(std::size_t(240) * 180, 0);
  for (std::size_t y = 30; y < 150; ++y) {
    for (std::size_t x = 20; x < 200; ++x) {
      mask[y * 240 + x] = 1;
    }
  }
  const GreyView<std::uint8_t> mask_view{mask.data(), 240, 180, 240};
  struct Case {
    bool upsample;
    std::size_t capacity;
    bool masked;
  };
  for (const Case c : {Case{false, 4000, false}, Case{true, 4000, false}, Case{true, 40, false},
                       Case{false, 4000, true}}) {
    SiftOptions one;
    one.upsample = c.upsample;
    const Result a = extract(img, one, c.capacity, c.masked ? mask_view : GreyView<std::uint8_t>{});
    ASSERT_GT(a.keypoints.size(), 30u);
    for (const int threads : {2, 3}) {
      SiftOptions many = one;
      many.threads = threads;
      const Result b =
          extract(img, many, c.capacity, c.masked ? mask_view : GreyView<std::uint8_t>{});
      const auto where = ::testing::Message() << "upsample " << c.upsample << " capacity "
                                              << c.capacity << " threads " << threads;
      EXPECT_EQ(b.stats.candidates, a.stats.candidates) << where;
      EXPECT_EQ(b.stats.truncated, a.stats.truncated) << where;
      ASSERT_EQ(b.keypoints.size(), a.keypoints.size()) << where;
      for (std::size_t i = 0; i < a.keypoints.size(); ++i) {
        const Keypoint& p = a.keypoints[i];
        const Keypoint& q = b.keypoints[i];
        ASSERT_TRUE(p.x == q.x && p.y == q.y && p.sigma == q.sigma &&
                    p.orientation == q.orientation && p.response == q.response &&
                    p.octave == q.octave && p.level == q.level)
            << where << " keypoint " << i;
        ASSERT_EQ(a.descriptors[i], b.descriptors[i]) << where << " descriptor " << i;
      }
    }
  }
}

TEST(Sift, BudgetKeepsTheStrongestAndSaysSo) {
  const auto blobs = random_blobs(150, 200.0f, 200.0f, 5);
  const Image img = render(blobs, 200, 200);
  const Result all = extract(img);
  ASSERT_GT(all.keypoints.size(), 40u);
  EXPECT_FALSE(all.stats.truncated);
  EXPECT_EQ(all.stats.candidates, all.keypoints.size());
  const Result some = extract(img, {}, 25);
  EXPECT_TRUE(some.stats.truncated);
  EXPECT_EQ(some.stats.keypoints, 25u);
  EXPECT_EQ(some.stats.candidates, all.keypoints.size());
  // Both lists are strongest first: the budgeted one is the head of the full one.
  for (std::size_t i = 0; i < 25; ++i) {
    EXPECT_EQ(some.keypoints[i].x, all.keypoints[i].x);
    EXPECT_EQ(some.keypoints[i].response, all.keypoints[i].response);
    EXPECT_EQ(some.descriptors[i], all.descriptors[i]);
  }
  for (std::size_t i = 1; i < all.keypoints.size(); ++i) {
    EXPECT_GE(all.keypoints[i - 1].response, all.keypoints[i].response);
  }
}

TEST(Sift, MaskKeepsOnlyItsKeypoints) {
  const auto blobs = random_blobs(150, 200.0f, 200.0f, 9);
  const Image img = render(blobs, 200, 200);
  std::vector<std::uint8_t> mask(200 * 200, 0);
  for (std::size_t y = 0; y < 200; ++y) {
    for (std::size_t x = 100; x < 200; ++x) {
      mask[y * 200 + x] = 255;
    }
  }
  const Result all = extract(img);
  const Result right = extract(img, {}, 4000, GreyView<std::uint8_t>{mask.data(), 200, 200, 200});
  std::size_t expected = 0;
  for (const Keypoint& k : all.keypoints) {
    expected += std::lround(k.x) >= 100 ? 1 : 0;
  }
  EXPECT_EQ(right.keypoints.size(), expected);
  EXPECT_GT(expected, 10u);
  for (const Keypoint& k : right.keypoints) {
    EXPECT_GE(std::lround(k.x), 100);
  }
}

TEST(Sift, ReusedAcrossImagesOfAnySizeUpToItsMaximum) {
  const auto blobs = random_blobs(100, 150.0f, 150.0f, 2);
  const Image big = render(blobs, 160, 120);
  const Image small = render(blobs, 90, 70);
  auto sift = Sift::create(160, 120, 3000).value();
  const auto first = sift.extract(big.view()).value();
  const std::vector<Keypoint> kept(sift.keypoints().begin(), sift.keypoints().end());
  ASSERT_TRUE(sift.extract(small.view()));
  const Result fresh = extract(small);
  ASSERT_EQ(sift.keypoints().size(), fresh.keypoints.size());
  for (std::size_t i = 0; i < fresh.keypoints.size(); ++i) {
    EXPECT_EQ(sift.keypoints()[i].x, fresh.keypoints[i].x);
    EXPECT_EQ(sift.descriptors()[i], fresh.descriptors[i]);
  }
  const auto again = sift.extract(big.view()).value();
  EXPECT_EQ(again.keypoints, first.keypoints);
  for (std::size_t i = 0; i < kept.size(); ++i) {
    EXPECT_EQ(sift.keypoints()[i].y, kept[i].y);
  }
}

TEST(Sift, EightBitAndFloatInputsAgree) {
  const auto blobs = random_blobs(100, 150.0f, 150.0f, 4);
  Image img = render(blobs, 150, 150);
  std::vector<std::uint8_t> bytes(img.pixels.size());
  for (std::size_t i = 0; i < bytes.size(); ++i) {
    bytes[i] = std::uint8_t(std::lround(img.pixels[i] * 255.0f));
    img.pixels[i] = float(bytes[i]) / 255.0f;
  }
  auto sift = Sift::create(150, 150, 3000).value();
  ASSERT_TRUE(sift.extract(GreyView<std::uint8_t>{bytes.data(), 150, 150, 150}));
  const std::vector<Keypoint> from_bytes(sift.keypoints().begin(), sift.keypoints().end());
  const Result from_floats = extract(img);
  ASSERT_EQ(from_bytes.size(), from_floats.keypoints.size());
  for (std::size_t i = 0; i < from_bytes.size(); ++i) {
    // 1/255 as a product or a quotient differs in the last bit on some targets.
    EXPECT_NEAR(from_bytes[i].x, from_floats.keypoints[i].x, 2e-3f);
  }
}

}  // namespace
