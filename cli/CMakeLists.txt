add_executable(aamopt main.cpp)
target_link_libraries(aamopt PRIVATE aamio aamio_openmesh CLI11::CLI11 fmt::fmt nlohmann_json::nlohmann_json aam_warnings)
