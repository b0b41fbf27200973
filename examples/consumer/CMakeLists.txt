# A simulator's own project using the installed steercal package (docs/realtime.md, "The
# library API"): cmake -S . -B build -DCMAKE_PREFIX_PATH=<steercal's install prefix>.
cmake_minimum_required(VERSION 3.25)
project(steercal_consumer LANGUAGES CXX)
find_package(steercal 0.1 REQUIRED)
add_executable(drive_one_second drive_one_second.cpp)
target_link_libraries(drive_one_second PRIVATE steercal::steercal)
