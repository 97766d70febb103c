# A project outside imd's tree that uses the installed package (install.consumer builds it with
# CMAKE_PREFIX_PATH set to the prefix).
cmake_minimum_required(VERSION 3.25)
project(imd_consumer LANGUAGES CXX)

find_package(imd REQUIRED)
add_executable(imd_consumer main.cpp)
target_compile_options(imd_consumer PRIVATE -Wall -Wextra -Werror)
target_link_libraries(imd_consumer PRIVATE imd::pipeline)
