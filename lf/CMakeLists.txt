set(lf_gl_sources src/gles/egl_platform.cpp)
if(LFR_WITH_GLES)
  # The shaders are compiled into the library (no files looked for at run time).
  include(LfrEmbedText)
  set(lf_shaders
    ${CMAKE_CURRENT_SOURCE_DIR}/src/gles/shaders/proxy.vert
    ${CMAKE_CURRENT_SOURCE_DIR}/src/gles/shaders/fullscreen.vert
    ${CMAKE_CURRENT_SOURCE_DIR}/src/gles/shaders/light_field.frag
    ${CMAKE_CURRENT_SOURCE_DIR}/src/gles/shaders/warp.vert
    ${CMAKE_CURRENT_SOURCE_DIR}/src/gles/shaders/warp.frag
    ${CMAKE_CURRENT_SOURCE_DIR}/src/gles/shaders/compare_rows.frag
    ${CMAKE_CURRENT_SOURCE_DIR}/src/gles/shaders/compare_sum.frag
    ${CMAKE_CURRENT_SOURCE_DIR}/src/gles/shaders/depth_code.glsl)
  lfr_embed_text(OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/shaders.cpp NAMESPACE lfr::lf::shaders
                 FILES ${lf_shaders})
  list(APPEND lf_gl_sources src/gles/egl_context.cpp src/gles/gl_program.cpp
       src/gles/gles_renderer.cpp
       ${CMAKE_CURRENT_BINARY_DIR}/shaders.cpp)
  set(lf_private_deps PkgConfig::LFR_EGL PkgConfig::LFR_GLES)
else()
  list(APPEND lf_gl_sources src/gles/egl_context_unavailable.cpp src/gles/gl_program_unavailable.cpp
       src/gles/gles_renderer_unavailable.cpp)
  set(lf_private_deps "")
endif()

lfr_add_room(lf
  SOURCES
    src/error.cpp
    src/geometry/camera_frame.cpp
    src/geometry/icosphere.cpp
    src/geometry/icosphere_locate.cpp
    src/geometry/parabolic_map.cpp
    src/geometry/view.cpp
    src/storage/codec.cpp
    src/storage/etc_blocks.cpp
    src/storage/light_field_file.cpp
    src/render/cpu_renderer.cpp
    src/render/cpu_renderer_compare.cpp
    src/render/cpu_warp.cpp
    src/render/depth_pyramid.cpp
    src/render/prepared_light_field.cpp
    src/render/warp_depth_cache.cpp
    src/render/warp_levels.cpp
    src/render/ray_cast_geometry.cpp
    src/render/view_comparison.cpp
    ${lf_gl_sources}
  PUBLIC_DEPS lfr::platform glm::glm
  PRIVATE_DEPS ${lf_private_deps})

# Offline: ground truth from meshes (BVH ray casting, rasterising), acquiring light fields
# from them, and the block-codec encoders (libsquish, where the build has it). The lfr
# program and the tests link it; the onboard module never does.
set(lf_offline_sources
  src/offline/acquisition.cpp
  src/offline/camera_workers.cpp
  src/offline/codec_encoder.cpp
  src/offline/etc_encoder.cpp
  src/offline/mesh.cpp
  src/offline/mesh_bvh.cpp
  src/offline/mesh_rasteriser.cpp
  src/offline/mesh_renderer.cpp)
if(TARGET lfr_squish)
  list(APPEND lf_offline_sources src/offline/block_encoder_squish.cpp)
  set(lf_offline_private_deps lfr_squish)
else()
  list(APPEND lf_offline_sources src/offline/block_encoder_unavailable.cpp)
  set(lf_offline_private_deps "")
endif()
lfr_add_room(lf_offline KIND offline
  SOURCES ${lf_offline_sources}
  PUBLIC_DEPS lfr::lf
  PRIVATE_DEPS ${lf_offline_private_deps})
