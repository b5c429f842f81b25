# A program built against an installed libmix:
#   cmake -S examples/consumer -B build/consumer -DCMAKE_PREFIX_PATH=$HOME/.local
#   cmake --build build/consumer && build/consumer/consumer
cmake_minimum_required(VERSION 3.22)
project(mix_consumer LANGUAGES CXX)

find_package(mix 0.1 CONFIG REQUIRED)

add_executable(consumer consumer.cpp)
target_link_libraries(consumer PRIVATE mix::mix)

# The same program against the static library (checks its exported link dependencies).
add_executable(consumer_static consumer.cpp)
target_link_libraries(consumer_static PRIVATE mix::mix_static)
