# aam_raytrace: triangle scenes for ray tracing (Embree 3), beside the layers
# (it uses nothing of aamopt): the lightmap baker (filters/) and the renderer
# (render/) trace through it. No Embree type in its header.
find_package(embree 3 REQUIRED)
add_library(aam_raytrace STATIC src/scene.cpp)
target_include_directories(aam_raytrace PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(aam_raytrace PRIVATE embree aam_warnings)
