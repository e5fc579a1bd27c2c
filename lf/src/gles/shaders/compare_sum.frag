// Analysis by synthesis, second reduction: fragment k adds up candidate k's row sums, so that
// only one set of sums per candidate is read back. (The host prepends the #version line.)

precision highp float;
precision highp int;
precision highp usampler2D;

uniform usampler2D u_row_sums;
uniform usampler2D u_row_missing;
uniform int u_height;

layout(location = 0) out uvec4 o_sums;
layout(location = 1) out uvec4 o_missing;

void main() {
  int k = int(gl_FragCoord.x);
  vec4 sums = vec4(0.0);
  float missing = 0.0;
  for (int y = 0; y < u_height; ++y) {
    sums += uintBitsToFloat(texelFetch(u_row_sums, ivec2(k, y), 0));
    missing += uintBitsToFloat(texelFetch(u_row_missing, ivec2(k, y), 0).r);
  }
  o_sums = floatBitsToUint(sums);
  o_missing = uvec4(floatBitsToUint(missing), 0u, 0u, 0u);
}
