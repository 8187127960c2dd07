# aam_image: pictures in memory, PNG and Radiance HDR out (libpng), BMP,
# TGA, JPG and PNG in (stb_image; Debian's libstb.so holds the
# implementation), beside the layers: it uses nothing of aamopt but
# libaamio's Status. For the renderer (render/) and the lightmap baker.
find_package(PNG REQUIRED)
find_package(PkgConfig REQUIRED)
# note: an imported target's include directories are SYSTEM for us, which
# keeps stb's -Wextra noise out of our builds.
pkg_check_modules(STB REQUIRED IMPORTED_TARGET stb)
add_library(aam_image STATIC src/image.cpp src/png_writer.cpp src/hdr_writer.cpp src/decode.cpp)
target_include_directories(aam_image PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(aam_image PUBLIC aamio PRIVATE PNG::PNG PkgConfig::STB aam_warnings)
