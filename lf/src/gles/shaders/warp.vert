// RenderMode::warp's first pass: the cameras' depth maps forward-warped into the view. Each
// camera's map is a grid mesh, a vertex every u_stride texels (the level of detail that puts
// neighbouring vertices at most kWarpSpacing pixels apart in this view: gles_renderer.cpp),
// displaced to the 3D point its depth gives, and depth-tested: each pixel keeps the nearest
// surface any drawn camera shows there. The resolve (light_field.frag, MODE 3) confirms that
// surface, or starts the ray casters' search just in front of it. Triangles across a depth
// edge stay (a sheet between the two surfaces is in front of whatever the ray meets behind
// it, so the search still finds it); an empty texel takes its nearest neighbour's depth, so
// that the mesh reaches the silhouette, and a triangle with a vertex none of whose neighbours
// has a depth is not drawn. Instance i draws camera u_cams[i]. (The host prepends the
// #version line and DATA_WIDTH.)

precision highp float;
precision highp int;
precision highp usampler2DArray;
precision highp sampler2D;

// u_depth (unit 1, as the ray caster's) and depth_code(): depth_code.glsl, from the host
uniform sampler2D u_cameras;      // per camera: position, then the columns of to_camera

uniform int u_cams[WARP_BATCH];  // the cameras drawn, by instance
uniform int u_stride;            // texels between vertices
uniform int u_grid;              // vertices per row
uniform int u_resolution;
uniform float u_half_res;
uniform float u_texels_per_q;
uniform float u_depth_near;
uniform float u_depth_scale;
uniform mat3 u_rotation;  // pose: model -> camera
uniform vec3 u_translation;
uniform vec4 u_intrinsics;  // fx, fy, cx, cy
uniform vec2 u_view_size;
uniform vec2 u_depth_range;  // view depths (z_lo, z_hi): window depth 0 and 1

out float v_valid;  // 1 at a vertex with a depth: a fragment below 1 is not drawn

const uint kDepthEmpty = 65535u;

ivec2 at(int i) { return ivec2(i % DATA_WIDTH, i / DATA_WIDTH); }

uint code_at(int tx, int ty, int cam) {
  if (tx < 0 || ty < 0 || tx >= u_resolution || ty >= u_resolution) {
    return kDepthEmpty;
  }
  return depth_code(map_at(cam, ivec2(tx, ty), ivec2(u_resolution)));
}

void main() {
  int cam = u_cams[gl_InstanceID];
  int tx = min((gl_VertexID % u_grid) * u_stride, u_resolution - 1);
  int ty = min((gl_VertexID / u_grid) * u_stride, u_resolution - 1);
  uint code = code_at(tx, ty, cam);
  v_valid = 1.0;
  if (code == kDepthEmpty) {
    for (int j = -1; j <= 1; ++j) {
      for (int i = -1; i <= 1; ++i) {
        code = min(code, code_at(tx + i * u_stride, ty + j * u_stride, cam));
      }
    }
    if (code == kDepthEmpty) {
      v_valid = 0.0;
      code = 0u;
    }
  }
  float dist = u_depth_near + float(code) * u_depth_scale;
  // The texel's direction in the camera's frame (the parabolic map inverted), then the model.
  vec2 q = (vec2(float(tx), float(ty)) + 0.5 - u_half_res) / u_texels_per_q;
  float qq = dot(q, q);
  vec3 local = vec3(2.0 * q, 1.0 - qq) / (1.0 + qq);
  int base = 4 * cam;
  vec3 position = texelFetch(u_cameras, at(base), 0).xyz;
  mat3 to_camera = mat3(texelFetch(u_cameras, at(base + 1), 0).xyz,
                        texelFetch(u_cameras, at(base + 2), 0).xyz,
                        texelFetch(u_cameras, at(base + 3), 0).xyz);
  vec3 c = u_rotation * (position + dist * (transpose(to_camera) * local)) + u_translation;
  vec2 scale = 2.0 * u_intrinsics.xy / u_view_size;
  vec2 offset = 2.0 * u_intrinsics.zw / u_view_size - 1.0;
  // Window depth d = (1/z_lo - 1/z) / (1/z_lo - 1/z_hi): clip z affine in the view point, so
  // that GL interpolates it across a triangle as the surface's.
  float span = 1.0 / u_depth_range.x - 1.0 / u_depth_range.y;
  float a = 2.0 / (u_depth_range.x * span) - 1.0;
  float b = -2.0 / span;
  gl_Position = vec4(scale * c.xy + offset * c.z, a * c.z + b, c.z);
}
