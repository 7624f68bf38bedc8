# A tiny project outside the tree that uses an installed aniquad through find_package.
cmake_minimum_required(VERSION 3.20)
project(aniquad_consumer LANGUAGES C CXX)
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
find_package(aniquad REQUIRED)
add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE aniquad::fe)
