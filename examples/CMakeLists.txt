# Programs may use fmt, CLI11 and nlohmann-json (Debian packages), never the library itself.
find_package(fmt REQUIRED)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json REQUIRED)

# Every sub-folder with a CMakeLists.txt is one program (or a small group of them).
radar_extract_add_subfolders()
