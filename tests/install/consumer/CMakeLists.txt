cmake_minimum_required(VERSION 3.25)
project(accattack_consumer LANGUAGES CXX)

find_package(accattack CONFIG REQUIRED)

add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE accattack::core)
