cmake_minimum_required(VERSION 3.18)
project(divecore_consumer LANGUAGES CXX)

find_package(divecore CONFIG REQUIRED)
message(STATUS "consumer: divecore ${divecore_VERSION} from ${divecore_DIR}")

add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE divecore::divecore)
