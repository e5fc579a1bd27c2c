// Analysis by synthesis, first reduction: fragment (k, y) sums candidate k's row y against
// the observed image (lf::compare_view's rules: the pixels the candidate covers and those the
// observed mask marks; luma BT.601 from the 8-bit colours; depths where both have one). Sums
// go out as float bits in integer targets, which every GLES 3.0 driver can render and read.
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
uniform int u_width;
uniform int u_columns;               // tiles per atlas row
uniform ivec2 u_tile_size;

layout(location = 0) out uvec4 o_sums;     // intensity_ssd, depth_ssd, pixels, depth_pixels
layout(location = 1) out uvec4 o_missing;  // depth_missing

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
  for (int x = 0; x < u_width; ++x) {
    vec4 r = texelFetch(u_rendered, tile + ivec2(x, y), 0);
    bool covered = r.a > 0.5;
    bool marked = u_has_mask && texelFetch(u_observed_mask, ivec2(x, y), 0).r > 0.0;
    if (!covered && !marked) {
      continue;
    }
    pixels += 1.0;
    float e = (covered ? luma(r.rgb) : 0.0) - luma(texelFetch(u_observed, ivec2(x, y), 0).rgb);
    intensity += e * e;
    if (u_has_depth) {
      float zr = covered ? unpack_depth(texelFetch(u_rendered_depth, tile + ivec2(x, y), 0)) : 0.0;
      float zo = texelFetch(u_observed_depth, ivec2(x, y), 0).r;
      if (zr > 0.0 && zo > 0.0) {
        depth_ssd += (zr - zo) * (zr - zo);
        depth_pixels += 1.0;
      } else if (zr > 0.0 || zo > 0.0) {
        missing += 1.0;
      }
    }
  }
  o_sums = floatBitsToUint(vec4(intensity, depth_ssd, pixels, depth_pixels));
  o_missing = uvec4(floatBitsToUint(missing), 0u, 0u, 0u);
}
