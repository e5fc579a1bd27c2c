// ASTC colour against lfr's ETC2 at the same bits a texel, over a light field's colour maps (an
// experiment for issue 17; not built with the project: libastcenc is not one of its
// dependencies). Build and run from the repository root after a release build:
//   apt-get install libastcenc-dev
//   g++ -O2 -std=c++23 -I lf/include -I platform/include bench/experiments/astc_vs_etc2.cpp \
//     build/release/lf/liblfr_lf.a build/release/platform/liblfr_platform.a -lastcenc -o
//     astc_vs_etc2
//   ./astc_vs_etc2 RAW.lf ETC2.lf EFFORT CAMERA_STEP     (e.g. banana_raw.lf banana_etc2_eac.lf 60
//   16)
// Prints the colour PSNR against raw over the object's texels (all, blocks wholly on the object,
// blocks part empty) and the coverage errors, for ETC2 and ASTC 4x4, 5x4, 5x5, 6x5 and 6x6.
extern "C" {
#include <astcenc.h>
}
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <vector>
#include "lfr/lf/storage/codec.hpp"
#include "lfr/lf/storage/light_field_file.hpp"
using namespace lfr::lf;
struct Acc {
  double se = 0, n = 0, se_full = 0, n_full = 0;
  long cov = 0;
  void print(const char* what) const {
    std::printf("%-22s PSNR %.2f (opaque blocks %.2f, part-empty %.2f), coverage errors %ld\n",
                what, 10 * std::log10(255.0 * 255.0 / (se / n)),
                10 * std::log10(255.0 * 255.0 / (se_full / n_full)),
                10 * std::log10(255.0 * 255.0 / ((se - se_full) / (n - n_full))), cov);
  }
};
void add(Acc& a, const std::vector<std::uint8_t>& rgb0, const std::vector<std::uint16_t>& d0,
         const std::uint8_t* got, int stride, const bool* opaque, std::uint32_t r) {
  for (std::uint32_t i = 0; i < r * r; ++i) {
    bool used = d0[i] != kDepthEmpty;
    if (used != opaque[i]) {
      ++a.cov;
      continue;
    }
    if (!used)
      continue;
    double e = 0;
    for (int k = 0; k < 3; ++k) {
      double x = double(got[i * stride + k]) - rgb0[i * 3 + k];
      e += x * x;
    }
    std::uint32_t x = i % r, y = i / r, bx = x & ~3u, by = y & ~3u;
    bool full = true;
    for (std::uint32_t t = 0; t < 16; ++t)
      full = full && d0[(by + t / 4) * r + bx + t % 4] != kDepthEmpty;
    a.se += e;
    a.n += 3;
    if (full) {
      a.se_full += e;
      a.n_full += 3;
    }
  }
}
int main(int argc, char** argv) {
  auto raw = LightFieldFile::open(argv[1]);
  auto etc = LightFieldFile::open(argv[2]);
  const float quality = std::atof(argv[3]);
  const int step = std::atoi(argv[4]);
  const auto& info = raw->info();
  const std::uint32_t r = info.resolution;
  std::vector<std::uint8_t> rgb0(r * r * 3), rgbe(r * r * 3);
  std::vector<std::uint16_t> d0(r * r), de(r * r);
  const int sizes[][2] = {{4, 4}, {5, 4}, {5, 5}, {6, 5}, {6, 6}};
  Acc etc_acc;
  Acc acc[5];
  std::vector<bool> dummy;
  for (int s = 0; s < 5; ++s) {
    astcenc_config cfg;
    astcenc_config_init(ASTCENC_PRF_LDR, sizes[s][0], sizes[s][1], 1, quality,
                        ASTCENC_FLG_USE_ALPHA_WEIGHT, &cfg);
    astcenc_context* ctx;
    if (astcenc_context_alloc(&cfg, 1, &ctx) != ASTCENC_SUCCESS)
      return 1;
    for (std::uint32_t c = 0; c < info.cameras; c += step) {
      decode_maps(raw->info().codec, r, raw->colour_map(c), raw->depth_map(c), rgb0, d0);
      std::vector<std::uint8_t> rgba(r * r * 4), out(r * r * 4);
      for (std::uint32_t i = 0; i < r * r; ++i) {
        bool u = d0[i] != kDepthEmpty;
        for (int k = 0; k < 3; ++k)
          rgba[i * 4 + k] = u ? rgb0[i * 3 + k] : 0;
        rgba[i * 4 + 3] = u ? 255 : 0;
      }
      void* in_slice = rgba.data();
      void* out_slice = out.data();
      astcenc_image img{r, r, 1, ASTCENC_TYPE_U8, &in_slice};
      astcenc_image oimg{r, r, 1, ASTCENC_TYPE_U8, &out_slice};
      const unsigned bx = (r + sizes[s][0] - 1) / sizes[s][0],
                     by = (r + sizes[s][1] - 1) / sizes[s][1];
      std::vector<std::uint8_t> blocks(bx * by * 16);
      astcenc_swizzle sw{ASTCENC_SWZ_R, ASTCENC_SWZ_G, ASTCENC_SWZ_B, ASTCENC_SWZ_A};
      astcenc_compress_image(ctx, &img, &sw, blocks.data(), blocks.size(), 0);
      astcenc_compress_reset(ctx);
      astcenc_decompress_image(ctx, blocks.data(), blocks.size(), &oimg, &sw, 0);
      astcenc_decompress_reset(ctx);
      std::vector<char> op(r * r);
      for (std::uint32_t i = 0; i < r * r; ++i)
        op[i] = out[i * 4 + 3] >= 128;
      add(acc[s], rgb0, d0, out.data(), 4, reinterpret_cast<bool*>(op.data()), r);
      if (s == 0) {
        decode_maps(etc->info().codec, r, etc->colour_map(c), etc->depth_map(c), rgbe, de);
        std::vector<char> eo(r * r);
        for (std::uint32_t i = 0; i < r * r; ++i)
          eo[i] = de[i] != kDepthEmpty;
        add(etc_acc, rgb0, d0, rgbe.data(), 3, reinterpret_cast<bool*>(eo.data()), r);
      }
    }
    astcenc_context_free(ctx);
  }
  etc_acc.print("etc2 (4.00 bpp)");
  const char* names[] = {"astc 4x4 (8.00 bpp)", "astc 5x4 (6.40 bpp)", "astc 5x5 (5.12 bpp)",
                         "astc 6x5 (4.27 bpp)", "astc 6x6 (3.56 bpp)"};
  for (int s = 0; s < 5; ++s)
    acc[s].print(names[s]);
}
