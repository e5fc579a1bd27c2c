// Analysis by synthesis, second reduction: fragment k adds up candidate k's row sums, so that
// only one set of sums per candidate is read back. The four targets are compare_rows.frag's.
// (The host prepends the #version line.)

precision highp float;
precision highp int;
precision highp usampler2D;

uniform usampler2D u_row_sums;
uniform usampler2D u_row_counts;
uniform usampler2D u_row_moments;
uniform usampler2D u_row_cross;
uniform int u_height;

layout(location = 0) out uvec4 o_sums;
layout(location = 1) out uvec4 o_counts;
layout(location = 2) out uvec4 o_moments;
layout(location = 3) out uvec4 o_cross;

void main() {
  int k = int(gl_FragCoord.x);
  vec4 sums = vec4(0.0);
  vec4 counts = vec4(0.0);
  vec4 moments = vec4(0.0);
  vec4 products = vec4(0.0);
  for (int y = 0; y < u_height; ++y) {
    sums += uintBitsToFloat(texelFetch(u_row_sums, ivec2(k, y), 0));
    counts += uintBitsToFloat(texelFetch(u_row_counts, ivec2(k, y), 0));
    moments += uintBitsToFloat(texelFetch(u_row_moments, ivec2(k, y), 0));
    products += uintBitsToFloat(texelFetch(u_row_cross, ivec2(k, y), 0));
  }
  o_sums = floatBitsToUint(sums);
  o_counts = floatBitsToUint(counts);
  o_moments = floatBitsToUint(moments);
  o_cross = floatBitsToUint(products);
}
