# A C++ program against an installed cellmatrix (install_test.sh builds it).
cmake_minimum_required(VERSION 3.25)
project(cellmatrix_consumer LANGUAGES CXX)
find_package(cellmatrix REQUIRED)
add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE cellmatrix::cellmatrix)
