// The light-field ray caster, one fragment per pixel: the same steps as lf::CpuRenderer's
// trace() (cpu_renderer.cpp), so that both backends render the same image. The host prepends
// the #version line and MODE (0 naive, 1 paper, 2 fast, 3 warp: the resolve after warp.vert's
// pass, CpuWarp's confirmation of the warped surface, else fast's search from just in front of
// it).
//
// Data textures are laid out W texels wide (DATA_WIDTH, also from the host): item i sits at
// (i % W, i / W).

precision highp float;
precision highp int;
precision highp sampler2D;
precision highp usampler2D;
precision highp sampler2DArray;
precision highp usampler2DArray;

// u_colour, u_depth (a map a tile of a layer: map_at()) and depth_code(): depth_code.glsl,
// inserted by the host before this
// u_pyramid: min/max per cell (RG16UI; with depth blocks RG8UI, BC4 from level 1), tiled as
// the maps
uniform usampler2DArray u_pyramid;
uniform sampler2D u_cameras;        // per camera: position, then the columns of to_camera
uniform sampler2D u_normals;        // per triangle: its three edge-plane normals
uniform usampler2D u_triangles;     // per triangle: its three camera ids
uniform usampler2D u_table;         // the cube-map cells' offsets, then their candidates
uniform sampler2D u_warp_depth;     // warp: the nearest warped surface per pixel (1: none)

uniform mat3 u_to_model;     // transpose of the pose's rotation
uniform vec3 u_origin;       // camera centre, model frame
uniform vec3 u_rotation_z;   // third row of the pose's rotation
uniform float u_translation_z;
uniform vec4 u_intrinsics;   // fx, fy, cx, cy
uniform vec2 u_tile_origin;  // where this view's tile starts in the target (pixels)

uniform vec3 u_centre;
uniform float u_object_radius;
uniform float u_camera_radius;
uniform float u_step;          // metres
uniform float u_tolerance;     // metres
uniform float u_discard;       // metres
uniform int u_resolution;
uniform float u_half_res;
uniform float u_texels_per_q;
uniform float u_cos_max;
uniform float u_depth_near;
uniform float u_depth_scale;   // metres per code
uniform vec3 u_box_min;
uniform vec3 u_box_max;
uniform int u_table_n;
uniform int u_table_cells;     // 6 n^2; candidates start after the cells + 1 offsets
uniform int u_pyramid_levels;
uniform ivec2 u_pyramid_origin[16];  // where each level starts in its layer of u_pyramid
uniform vec2 u_warp_range;         // warp: the view depths window depth 0 and 1 stand for
uniform vec2 u_tile_end;           // warp: one past the view's last pixel in the target
uniform float u_seed_margin;       // warp: how far in front of the warped surface to search

layout(location = 0) out vec4 o_colour;  // rgb, and alpha = coverage mask
layout(location = 1) out vec4 o_depth;   // the bytes of the float camera-frame z

const float kInfinity = 1.0e30;
const uint kDepthEmpty = 65535u;
const int kFirstLevel = 2;
const int kLongestStretch = 64;
const int kShortestStretch = 8;
const float kCodeSlack = 0.5;

ivec2 at(int i) { return ivec2(i % DATA_WIDTH, i / DATA_WIDTH); }

// The three cameras of the pixel's triangle.
int cam_id[3];
float cam_weight[3];
vec3 cam_position[3];
mat3 cam_rotation[3];

struct Projection {
  vec2 texel;
  float distance;
  bool covered;
};

Projection project(int k, vec3 x) {
  vec3 v = x - cam_position[k];
  vec3 local = cam_rotation[k] * v;
  Projection p;
  p.distance = length(v);
  p.covered = local.z >= u_cos_max * p.distance;
  float s = u_texels_per_q / (p.distance + local.z);
  p.texel = vec2(u_half_res + s * local.x, u_half_res + s * local.y);
  return p;
}

// The bilinear footprint of `texel` over the object texels of camera k's maps: the depth
// (kInfinity when less than half of the footprint is on the object), and with `colour` the
// weighted colour sum and the footprint's weight.
float footprint(int k, vec2 texel, bool colour, out vec3 rgb, out float weight) {
  float x = texel.x - 0.5;
  float y = texel.y - 0.5;
  float fx = floor(x);
  float fy = floor(y);
  float ax = x - fx;
  float ay = y - fy;
  int x0 = int(fx);
  int y0 = int(fy);
  float sum = 0.0;
  rgb = vec3(0.0);
  weight = 0.0;
  int layer = cam_id[k];
  for (int j = 0; j < 2; ++j) {
    for (int i = 0; i < 2; ++i) {
      int tx = x0 + i;
      int ty = y0 + j;
      if (tx < 0 || ty < 0 || tx >= u_resolution || ty >= u_resolution) {
        continue;
      }
      ivec3 at = map_at(layer, ivec2(tx, ty), ivec2(u_resolution));
      uint code = depth_code(at);
      if (code == kDepthEmpty) {
        continue;
      }
      float w = (i == 0 ? 1.0 - ax : ax) * (j == 0 ? 1.0 - ay : ay);
      sum += w * float(code);
      if (colour) {
        rgb += w * colour_texel(at).rgb;
      }
      weight += w;
    }
  }
  if (weight < 0.5) {
    return kInfinity;
  }
  return u_depth_near + (sum / weight) * u_depth_scale;
}

bool agrees(int k, Projection p) {
  if (!p.covered) {
    return false;
  }
  vec3 rgb;
  float weight;
  return abs(footprint(k, p.texel, false, rgb, weight) - p.distance) <= u_tolerance;
}

// The cameras' colour at x (CpuRenderer::shade).
bool shade(vec3 x, bool check_depth, out vec3 colour) {
  vec3 sum = vec3(0.0);
  float total = 0.0;
  for (int k = 0; k < 3; ++k) {
    float w = cam_weight[k];
    if (w <= 0.0) {
      continue;
    }
    Projection p = project(k, x);
    if (!p.covered) {
      continue;
    }
    vec3 rgb;
    float weight;
    float depth = footprint(k, p.texel, true, rgb, weight);
    if ((check_depth && !(abs(depth - p.distance) <= u_discard)) || weight <= 1.0e-6) {
      continue;
    }
    sum += w * rgb / weight;
    total += w;
  }
  colour = total > 0.0 ? sum / total : vec3(0.0);
  return total > 0.0;
}

// Icosphere::table_cell.
int table_cell(vec3 d) {
  vec3 a = abs(d);
  int face;
  float s;
  float t;
  float major;
  if (a.x >= a.y && a.x >= a.z) {
    face = d.x >= 0.0 ? 0 : 1;
    major = a.x;
    s = d.y;
    t = d.z;
  } else if (a.y >= a.z) {
    face = d.y >= 0.0 ? 2 : 3;
    major = a.y;
    s = d.z;
    t = d.x;
  } else {
    face = d.z >= 0.0 ? 4 : 5;
    major = a.z;
    s = d.x;
    t = d.y;
  }
  float n = float(u_table_n);
  float inv = major > 0.0 ? 0.5 / major : 0.0;
  int cs = int(clamp((s * inv + 0.5) * n, 0.0, n - 1.0));
  int ct = int(clamp((t * inv + 0.5) * n, 0.0, n - 1.0));
  return (face * u_table_n + cs) * u_table_n + ct;
}

// Icosphere::locate from its cube-map table: the first candidate that holds d, else the one
// it is least outside of (the CPU's hierarchical fallback, for slivers the table misses, is
// not repeated here: its answer differs only on a triangle's edge, where the weights agree).
void locate(vec3 d) {
  int cell = table_cell(d);
  int begin = int(texelFetch(u_table, at(cell), 0).r);
  int end = int(texelFetch(u_table, at(cell + 1), 0).r);
  int first = u_table_cells + 1;
  float best_depth = -2.0;
  int best = 0;
  vec3 best_w = vec3(-1.0);
  for (int c = begin; c < end; ++c) {
    int t = int(texelFetch(u_table, at(first + c), 0).r);
    float w0 = dot(d, texelFetch(u_normals, at(3 * t), 0).xyz);
    float w1 = dot(d, texelFetch(u_normals, at(3 * t + 1), 0).xyz);
    float w2 = dot(d, texelFetch(u_normals, at(3 * t + 2), 0).xyz);
    float sum = w0 + w1 + w2;
    vec3 w = sum > 0.0 ? vec3(w0, w1, w2) / sum : vec3(-1.0);
    float inside = min(w.x, min(w.y, w.z));
    if (inside > best_depth) {
      best_depth = inside;
      best = t;
      best_w = w;
    }
    if (inside >= 0.0) {
      break;
    }
  }
  uvec3 v = texelFetch(u_triangles, at(best), 0).rgb;
  cam_id[0] = int(v.x);
  cam_id[1] = int(v.y);
  cam_id[2] = int(v.z);
  cam_weight[0] = best_w.x;
  cam_weight[1] = best_w.y;
  cam_weight[2] = best_w.z;
  for (int k = 0; k < 3; ++k) {
    int base = 4 * cam_id[k];
    cam_position[k] = texelFetch(u_cameras, at(base), 0).xyz;
    cam_rotation[k] = mat3(texelFetch(u_cameras, at(base + 1), 0).xyz,
                           texelFetch(u_cameras, at(base + 2), 0).xyz,
                           texelFetch(u_cameras, at(base + 3), 0).xyz);
  }
}

// The samples along the ray: t_i = min(t0 + i step, t_end).
vec3 g_origin = vec3(0.0);
vec3 g_direction = vec3(0.0, 0.0, 1.0);
float g_t0 = 0.0;
float g_t_end = 0.0;

float ray_t(int i) { return min(g_t0 + float(i) * u_step, g_t_end); }
vec3 ray_point(int i) { return g_origin + ray_t(i) * g_direction; }

#if MODE >= 2
// std::bit_width (findMSB is GLSL ES 3.10, not 3.00).
int bit_width(int x) {
  int bits = 0;
  for (; x > 0; x >>= 1) {
    ++bits;
  }
  return bits;
}

// DepthPyramid::bounds: (min, max) codes over the cells covering the texel rectangle.
uvec2 bounds(int k, int x0, int y0, int x1, int y1) {
  int last = u_resolution - 1;
  x0 = max(x0, 0);
  y0 = max(y0, 0);
  x1 = min(x1, last);
  y1 = min(y1, last);
  if (x0 > x1 || y0 > y1) {
    return uvec2(kDepthEmpty, 0u);
  }
  int span = max(x1 - x0, y1 - y0) + 1;
  int level = max(kFirstLevel, bit_width(span - 1));
  while (level - kFirstLevel + 1 < u_pyramid_levels &&
         ((x0 >> level) + 1 < (x1 >> level) || (y0 >> level) + 1 < (y1 >> level))) {
    ++level;
  }
  level = min(level, kFirstLevel + u_pyramid_levels - 1);
  // At most two cells a side at this level: the four corners' cells (some the same cell,
  // which min/max do not mind), fetched without a loop.
  int layer = cam_id[k];
#if FINEST_IN_BLOCKS
  if (level == kFirstLevel) {  // the finest cells are the depth blocks themselves
    ivec2 b0 = ivec2(x0, y0) >> level;
    ivec2 b1 = ivec2(x1, y1) >> level;
    ivec2 blocks = ivec2(u_resolution / 4);
    uvec2 e = block_bounds(map_at(layer, b0, blocks));
    uvec2 f = block_bounds(map_at(layer, ivec2(b1.x, b0.y), blocks));
    uvec2 g = block_bounds(map_at(layer, ivec2(b0.x, b1.y), blocks));
    uvec2 h = block_bounds(map_at(layer, b1, blocks));
    return uvec2(min(min(e.x, f.x), min(g.x, h.x)), max(max(e.y, f.y), max(g.y, h.y)));
  }
#endif
  ivec2 origin = u_pyramid_origin[level - kFirstLevel];
  ivec2 c0 = origin + (ivec2(x0, y0) >> level);
  ivec2 c1 = origin + (ivec2(x1, y1) >> level);
  ivec2 size = ivec2(PYRAMID_WIDTH, PYRAMID_HEIGHT);
  uvec2 a = texelFetch(u_pyramid, map_at(layer, c0, size), 0).rg;
  uvec2 b = texelFetch(u_pyramid, map_at(layer, ivec2(c1.x, c0.y), size), 0).rg;
  uvec2 c = texelFetch(u_pyramid, map_at(layer, ivec2(c0.x, c1.y), size), 0).rg;
  uvec2 d = texelFetch(u_pyramid, map_at(layer, c1, size), 0).rg;
  uvec2 r = uvec2(min(min(a.x, b.x), min(c.x, d.x)), max(max(a.y, b.y), max(c.y, d.y)));
#if DEPTH_BC4 || DEPTH_EAC
  r = uvec2(widen_code8(r.x), widen_code8(r.y));  // 8-bit codes (widening keeps the order)
#endif
  return r;
}

// CpuRenderer::clear_until.
float clear_until(int k, float t_nearest, float nearest2, float margin_t, float ta, float tb,
                  Projection a, Projection b) {
  if (!a.covered || !b.covered) {
    return ta;
  }
  float chord = length(a.texel - b.texel);
  if (chord > u_texels_per_q) {
    return ta;
  }
  float margin = chord * chord / (4.0 * u_texels_per_q) + 0.5;
  vec2 lo = min(a.texel, b.texel) - margin;
  vec2 hi = max(a.texel, b.texel) + margin;
  uvec2 range = bounds(k, int(floor(lo.x)), int(floor(lo.y)), int(floor(hi.x)), int(floor(hi.y)));
  if (range.x > range.y) {
    return kInfinity;
  }
  float d_min = u_depth_near + (float(range.x) - kCodeSlack) * u_depth_scale;
  float d_max = u_depth_near + (float(range.y) + kCodeSlack) * u_depth_scale;
  float off = clamp(t_nearest, ta, tb) - t_nearest;
  float r_min = sqrt(nearest2 + off * off);
  float r_max = max(a.distance, b.distance);
  if (d_max < r_min - u_tolerance || d_min > r_max + u_tolerance) {
    return kInfinity;
  }
  return ta + max(d_min - u_tolerance - a.distance - margin_t, 0.0);
}

// CpuRenderer::first_agreement: the first sample in [begin, end) where camera k agrees.
int first_agreement(int k, int begin, int end) {
  vec3 oc = cam_position[k] - g_origin;
  float t_nearest = dot(oc, g_direction);
  float nearest2 = max(dot(oc, oc) - t_nearest * t_nearest, 0.0);
  float margin_t = u_step / 16.0;
  int i = begin;
  int n = kLongestStretch;
  Projection start = project(k, ray_point(i));
  while (i < end) {
    n = min(n, end - i);
    Projection stop = project(k, ray_point(i + n));
    float t_clear = clear_until(k, t_nearest, nearest2, margin_t, ray_t(i), ray_t(i + n), start,
                                stop);
    if (t_clear >= kInfinity) {
      i += n;
      start = stop;
      n = min(2 * n, kLongestStretch);
      continue;
    }
    float ahead = float(i) + ceil((t_clear - ray_t(i)) / u_step);
    if (ahead > float(i)) {
      i = min(int(ahead), i + n);
      if (i >= end) {
        break;
      }
      start = project(k, ray_point(i));
      continue;
    }
    int m = min(kShortestStretch, end - i);
    if (agrees(k, start)) {
      return i;
    }
    for (int j = i + 1; j < i + m; ++j) {
      if (agrees(k, project(k, ray_point(j)))) {
        return j;
      }
    }
    i += m;
    start = project(k, ray_point(i));
    n = 2 * kShortestStretch;
  }
  return end;
}
#endif

#if MODE == 3
// The warped surface along this pixel's ray (ray parameter t): the pixel's own, and the
// nearest of its 3x3 neighbourhood (for pinholes between the meshes); negative where none.
float g_seed_own = -1.0;
float g_seed_near = -1.0;

// CpuWarp's confirmation of a warped surface at x: moved along the ray onto the surface of
// the camera that sees one nearest there, it must agree within the tolerance (and then shade,
// which trace() does: its one call, as each call inlines every camera's colour decoding).
bool confirmed(vec3 x, vec3 d, out vec3 point) {
  float correction = kInfinity;
  int nearest = 0;
  for (int k = 0; k < 3; ++k) {
    if (cam_weight[k] <= 0.0) {
      continue;
    }
    Projection p = project(k, x);
    if (!p.covered) {
      continue;
    }
    vec3 rgb;
    float weight;
    float depth = footprint(k, p.texel, false, rgb, weight);
    if (depth < kInfinity && abs(depth - p.distance) < abs(correction)) {
      correction = depth - p.distance;
      nearest = k;
    }
  }
  if (!(abs(correction) <= 10.0 * u_discard)) {  // CpuWarp's kLargestCorrection
    return false;
  }
  // Moved onto that camera's surface until it agrees (CpuWarp moves once; a surface the view
  // sees slanted may need more, and each is cheaper than the search).
  for (int step = 0; step < 3 && abs(correction) > u_tolerance; ++step) {
    x += correction * d;
    Projection p = project(nearest, x);
    vec3 rgb;
    float weight;
    float depth = p.covered ? footprint(nearest, p.texel, false, rgb, weight) : kInfinity;
    if (!(depth < kInfinity)) {
      return false;
    }
    correction = depth - p.distance;
  }
  if (abs(correction) > u_tolerance) {
    return false;
  }
  point = x;
  return true;
}

// CpuWarp::settle: the depth of the surface found is where the ray meets the surface of the
// pixel's most weighted camera that sees it, two steps along the ray onto it.
vec3 settle(vec3 x, vec3 d) {
  // The cameras by weight, heaviest first, ties in slot order (as CpuWarp::settle).
  int order[3];
  order[0] = 0;
  order[1] = 1;
  order[2] = 2;
  for (int i = 1; i < 3; ++i) {
    for (int j = i; j > 0 && cam_weight[order[j]] > cam_weight[order[j - 1]]; --j) {
      int t = order[j];
      order[j] = order[j - 1];
      order[j - 1] = t;
    }
  }
  for (int n = 0; n < 3; ++n) {
    int k = order[n];
    if (cam_weight[k] <= 0.0) {
      continue;
    }
    vec3 rgb;
    float weight;
    Projection p = project(k, x);
    float depth = p.covered ? footprint(k, p.texel, false, rgb, weight) : kInfinity;
    if (!(depth < kInfinity && abs(depth - p.distance) <= u_discard)) {
      continue;
    }
    x += (depth - p.distance) * d;
    p = project(k, x);
    depth = p.covered ? footprint(k, p.texel, false, rgb, weight) : kInfinity;
    if (depth < kInfinity && abs(depth - p.distance) <= u_discard) {
      x += (depth - p.distance) * d;
    }
    return x;
  }
  return x;
}
#endif

// CpuRenderer::trace: whether the ray meets the object, and there its colour and point.
bool trace(vec3 o, vec3 d, out vec3 colour, out vec3 point) {
  colour = vec3(0.0);
  point = vec3(0.0);
  vec3 oc = o - u_centre;
  float b = dot(oc, d);
  float oc2 = dot(oc, oc);
  float disc = b * b - (oc2 - u_object_radius * u_object_radius);
  if (disc <= 0.0) {
    return false;
  }
  float root = sqrt(disc);
  float t_exit = -b + root;
  if (t_exit <= 0.0) {
    return false;
  }
  float t_enter = max(-b - root, 0.0);
  float disc_cam = b * b - (oc2 - u_camera_radius * u_camera_radius);
  float t_cam = -b - sqrt(max(disc_cam, 0.0));
  locate(oc + t_cam * d);
#if MODE == 3
  if (g_seed_near < 0.0) {
    return false;  // no camera's surface came here: as CpuWarp, nothing to show
  }
  // The warped surface, where confirmed, is the first point shaded; then the search's.
  vec3 seed;
  bool seeded = g_seed_own >= 0.0 && confirmed(o + g_seed_own * d, d, seed);
#endif
#if MODE == 0
  point = o + t_enter * d;
  return shade(point, false, colour);
#else
  g_origin = o;
  g_direction = d;
  g_t0 = t_enter;
  g_t_end = t_exit;
  int last = int(ceil((t_exit - t_enter) / u_step));
  float box_in = t_enter;
  float box_out = t_exit;
  for (int a = 0; a < 3; ++a) {
    float inv = 1.0 / d[a];
    float t1 = (u_box_min[a] - o[a]) * inv;
    float t2 = (u_box_max[a] - o[a]) * inv;
    box_in = max(box_in, min(t1, t2));
    box_out = min(box_out, max(t1, t2));
  }
#if MODE == 3
  bool searchable = box_in <= box_out;
  if (!searchable && !seeded) {
    return false;
  }
#else
  if (!(box_in <= box_out)) {
    return false;
  }
#endif
  int box_first = int(max(floor((box_in - t_enter) / u_step), 0.0));
  int box_last = min(int(max(ceil((box_out - t_enter) / u_step), 0.0)), last);
#if MODE == 3
  if (!searchable) {
    box_last = -1;  // the seed alone (box_first >= 0)
  }
#endif
#if MODE == 1
  for (int i = box_first; i <= box_last; ++i) {
    vec3 x = ray_point(i);
    for (int k = 0; k < 3; ++k) {
      if (cam_weight[k] > 0.0 && agrees(k, project(k, x))) {
        if (shade(x, true, colour)) {
          point = x;
          return true;
        }
        break;
      }
    }
  }
  return false;
#else
  int begin = box_first;
#if MODE == 3
  // CpuWarp's fallback: the search from in front of the nearest warped surface on.
  begin = max(begin, int(floor((g_seed_near - u_seed_margin - t_enter) / u_step)));
#endif
  while (true) {
    vec3 x;
#if MODE == 3
    if (seeded) {
      x = seed;
      seeded = false;
    } else
#endif
    {
      int first = box_last + 1;
      if (begin <= box_last) {
        for (int k = 0; k < 3; ++k) {
          if (cam_weight[k] > 0.0) {
            first = first_agreement(k, begin, first);
          }
        }
      }
      if (first > box_last) {
        break;
      }
      x = ray_point(first);
      begin = first + 1;
    }
    if (shade(x, true, colour)) {
      point = x;
      return true;
    }
  }
  return false;
#endif
#endif
}

void main() {
  vec2 pixel = gl_FragCoord.xy - u_tile_origin;  // pixel centre, as the CPU's x + 0.5
  vec3 d_cam = vec3((pixel.x - u_intrinsics.z) / u_intrinsics.x,
                    (pixel.y - u_intrinsics.w) / u_intrinsics.y, 1.0);
  vec3 d = normalize(u_to_model * d_cam);
#if MODE == 3
  // Window depth back to view depth, then to the ray's parameter (t = z |d_cam|).
  ivec2 centre = ivec2(gl_FragCoord.xy);
  ivec2 lo = ivec2(u_tile_origin);
  ivec2 hi = ivec2(u_tile_end) - 1;
  float per_z = length(d_cam);
  float own = texelFetch(u_warp_depth, centre, 0).r;
  float nearest = own;
  for (int j = -1; j <= 1; ++j) {
    for (int i = -1; i <= 1; ++i) {
      ivec2 at_pixel = clamp(centre + ivec2(i, j), lo, hi);
      nearest = min(nearest, texelFetch(u_warp_depth, at_pixel, 0).r);
    }
  }
  // Window depth d = (1/z_lo - 1/z) / (1/z_lo - 1/z_hi) (warp.vert).
  float span = 1.0 / u_warp_range.x - 1.0 / u_warp_range.y;
  g_seed_own = own < 1.0 ? per_z / (1.0 / u_warp_range.x - own * span) : -1.0;
  g_seed_near = nearest < 1.0 ? per_z / (1.0 / u_warp_range.x - nearest * span) : -1.0;
#endif
  vec3 colour;
  vec3 point;
  bool found = trace(u_origin, d, colour, point);
#if MODE == 3
  if (found) {
    point = settle(point, d);
  }
#endif
  float z = found ? dot(u_rotation_z, point) + u_translation_z : 0.0;
  uint bits = floatBitsToUint(z);
  o_colour = vec4(clamp(colour, 0.0, 1.0), found ? 1.0 : 0.0);
  o_depth = vec4(float(bits & 255u), float((bits >> 8) & 255u), float((bits >> 16) & 255u),
                 float(bits >> 24)) / 255.0;
}
