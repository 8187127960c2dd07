# aam_render: pictures of a document (Embree primary rays through
# aam_raytrace, smoothing-group normals, material colours, textures and
# lighting maps; TBB over rows), beside the layers: it uses libaamio,
# aam_raytrace and aam_image. For `aamopt render`, reports and previews.
find_package(TBB REQUIRED)
add_library(aam_render STATIC src/render.cpp src/camera.cpp)
target_include_directories(aam_render PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(aam_render PUBLIC aamio aam_image PRIVATE aam_raytrace TBB::tbb aam_warnings)
