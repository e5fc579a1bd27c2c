// The sphere proxy: a coarse mesh around the object's bounding sphere, drawn from the virtual
// viewpoint so that only pixels whose rays can meet the object run the ray caster. Its far
// side is drawn (the near side is culled), which covers the sphere's silhouette from outside
// and the whole view from inside. Window y is the image row (y down), so no flip is needed.
// (The host prepends the #version line.)

uniform mat3 u_rotation;     // pose: model -> camera
uniform vec3 u_translation;
uniform vec4 u_intrinsics;   // fx, fy, cx, cy
uniform vec2 u_view_size;    // width, height of one view

layout(location = 0) in vec3 a_position;  // model frame

void main() {
  vec3 c = u_rotation * a_position + u_translation;
  // Pixel (u, v) = (fx x / z + cx, fy y / z + cy), as homogeneous clip coordinates; z = 0
  // keeps the near side's clipping at w = 0 (the camera plane) and nothing else.
  vec2 scale = 2.0 * u_intrinsics.xy / u_view_size;
  vec2 offset = 2.0 * u_intrinsics.zw / u_view_size - 1.0;
  gl_Position = vec4(scale * c.xy + offset * c.z, 0.0, c.z);
}
