# Another vehicle domain's code using the suspension's topics: built against
# an installed suspension (cmake --install), not inside this project.
#   cmake -S deploy/examples/other-domain -B build-example -DCMAKE_PREFIX_PATH=<install prefix>
#   cmake --build build-example
cmake_minimum_required(VERSION 3.25)
project(suspension_other_domain_example LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

find_package(SuspensionTopics 0.1 REQUIRED)

add_executable(suspension-domain-example domain_example.cpp)
target_link_libraries(suspension-domain-example PRIVATE suspension::topics)
target_compile_options(suspension-domain-example PRIVATE -Wall -Wextra -Wpedantic)
