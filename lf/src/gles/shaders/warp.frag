// RenderMode::warp's first pass writes depth only (warp.vert says what). (The host prepends
// the #version line.)

precision highp float;

in float v_valid;

void main() {
  if (v_valid < 0.999) {
    discard;  // a triangle with a vertex that has no depth
  }
}
