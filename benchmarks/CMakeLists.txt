# Google Benchmark; each benchmark measures a reference side by side in the same run.
find_package(benchmark REQUIRED)
find_package(fmt REQUIRED)

# Every sub-folder with a CMakeLists.txt is one program (or a small group of them).
radar_extract_add_subfolders()
