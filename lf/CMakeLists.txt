set(lf_gl_sources src/egl_platform.cpp)
if(LFR_WITH_GLES)
  # The shaders are compiled into the library (no files looked for at run time).
  include(LfrEmbedText)
  set(lf_shaders
    ${CMAKE_CURRENT_SOURCE_DIR}/shaders/proxy.vert
    ${CMAKE_CURRENT_SOURCE_DIR}/shaders/fullscreen.vert
    ${CMAKE_CURRENT_SOURCE_DIR}/shaders/light_field.frag
    ${CMAKE_CURRENT_SOURCE_DIR}/shaders/compare_rows.frag
    ${CMAKE_CURRENT_SOURCE_DIR}/shaders/compare_sum.frag)
  lfr_embed_text(OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/shaders.cpp NAMESPACE lfr::lf::shaders
                 FILES ${lf_shaders})
  list(APPEND lf_gl_sources src/egl_context.cpp src/gl_program.cpp src/gles_renderer.cpp
       ${CMAKE_CURRENT_BINARY_DIR}/shaders.cpp)
  set(lf_private_deps PkgConfig::LFR_EGL PkgConfig::LFR_GLES)
else()
  list(APPEND lf_gl_sources src/egl_context_unavailable.cpp src/gl_program_unavailable.cpp
       src/gles_renderer_unavailable.cpp)
  set(lf_private_deps "")
endif()

lfr_add_room(lf
  SOURCES
    ${lf_gl_sources}
    src/camera_frame.cpp
    src/codec.cpp
    src/cpu_renderer.cpp
    src/cpu_renderer_compare.cpp
    src/depth_pyramid.cpp
    src/error.cpp
    src/icosphere.cpp
    src/icosphere_locate.cpp
    src/light_field_file.cpp
    src/parabolic_map.cpp
    src/ray_cast_geometry.cpp
    src/view.cpp
    src/view_comparison.cpp
  PUBLIC_DEPS lfr::platform glm::glm
  PRIVATE_DEPS ${lf_private_deps})

# Offline: ground truth from meshes (BVH ray casting, rasterising) and acquiring light fields
# from them. The lfr program and the tests link it; the onboard module never does.
lfr_add_room(lf_offline KIND offline
  SOURCES
    src/offline/acquisition.cpp
    src/offline/mesh.cpp
    src/offline/mesh_bvh.cpp
    src/offline/mesh_rasteriser.cpp
    src/offline/mesh_renderer.cpp
  PUBLIC_DEPS lfr::lf)
