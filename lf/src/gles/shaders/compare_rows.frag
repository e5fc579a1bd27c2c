// Analysis by synthesis, first reduction: fragment (k, y) sums candidate k's row y against
// the observed image (lf::compare_view's rules: the pixels the candidate covers and those the
// observed mask marks; luma BT.601 from the 8-bit colours; depths where both have one), with
// robust_score()'s moments, mask counts and truncated depth beside the plain sums. Sums go out
// as float bits in integer targets, which every GLES 3.0 driver can render and read; four
// targets of four, the most GLES 3.0 guarantees to draw at once.
// (The host prepends the #version line.)

precision highp float;
precision highp int;
precision highp sampler2D;
precision highp usampler2D;

uniform sampler2D u_rendered;        // the atlas: rgb + coverage in alpha
uniform sampler2D u_rendered_depth;  // the atlas: bytes of the float z
uniform sampler2D u_observed;        // RGB8
uniform sampler2D u_observed_depth;  // R32F, 0 invalid
uniform sampler2D u_observed_mask;   // R8, non-zero object
uniform bool u_has_depth;
uniform bool u_has_mask;
uniform float u_depth_truncation;    // tau, metres: depth_robust sums min(dz^2, tau^2)
uniform int u_width;
uniform int u_columns;               // tiles per atlas row
uniform ivec2 u_tile_size;

layout(location = 0) out uvec4 o_sums;     // intensity_ssd, depth_ssd, pixels, depth_pixels
layout(location = 1) out uvec4 o_counts;   // depth_missing, covered, only_rendered, only_observed
layout(location = 2) out uvec4 o_moments;  // sum_r, sum_o, sum_rr, sum_oo
layout(location = 3) out uvec4 o_cross;    // sum_ro, depth_robust, correlated

float luma(vec3 c) { return 0.299 * c.r + 0.587 * c.g + 0.114 * c.b; }

float unpack_depth(vec4 b) {
  uvec4 u = uvec4(round(b * 255.0));
  return uintBitsToFloat(u.r | (u.g << 8) | (u.b << 16) | (u.a << 24));
}

void main() {
  int k = int(gl_FragCoord.x);
  int y = int(gl_FragCoord.y);
  ivec2 tile = ivec2(k % u_columns, k / u_columns) * u_tile_size;
  float intensity = 0.0;
  float depth_ssd = 0.0;
  float pixels = 0.0;
  float depth_pixels = 0.0;
  float missing = 0.0;
  vec4 counts = vec4(0.0);   // (unused), covered, only_rendered, only_observed
  vec4 moments = vec4(0.0);
  float sum_ro = 0.0;
  float correlated = 0.0;
  float depth_robust = 0.0;
  float tau2 = u_depth_truncation * u_depth_truncation;
  for (int x = 0; x < u_width; ++x) {
    vec4 r = texelFetch(u_rendered, tile + ivec2(x, y), 0);
    bool covered = r.a > 0.5;
    bool marked = u_has_mask && texelFetch(u_observed_mask, ivec2(x, y), 0).r > 0.0;
    if (!covered && !marked) {
      continue;
    }
    pixels += 1.0;
    float lo = luma(texelFetch(u_observed, ivec2(x, y), 0).rgb);
    float lr = covered ? luma(r.rgb) : 0.0;
    float e = lr - lo;
    intensity += e * e;
    if (covered) {
      counts.y += 1.0;
      counts.z += (u_has_mask && !marked) ? 1.0 : 0.0;
      if (marked || !u_has_mask) {
        moments += vec4(lr, lo, lr * lr, lo * lo);
        sum_ro += lr * lo;
        correlated += 1.0;
      }
    } else {
      counts.w += 1.0;
    }
    if (u_has_depth) {
      float zr = covered ? unpack_depth(texelFetch(u_rendered_depth, tile + ivec2(x, y), 0)) : 0.0;
      float zo = texelFetch(u_observed_depth, ivec2(x, y), 0).r;
      if (zr > 0.0 && zo > 0.0) {
        depth_ssd += (zr - zo) * (zr - zo);
        depth_robust += min((zr - zo) * (zr - zo), tau2);
        depth_pixels += 1.0;
      } else if (zr > 0.0 || zo > 0.0) {
        missing += 1.0;
      }
    }
  }
  o_sums = floatBitsToUint(vec4(intensity, depth_ssd, pixels, depth_pixels));
  counts.x = missing;
  o_counts = floatBitsToUint(counts);
  o_moments = floatBitsToUint(moments);
  o_cross = floatBitsToUint(vec4(sum_ro, depth_robust, correlated, 0.0));
}
