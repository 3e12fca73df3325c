# A program outside the deckland tree: it finds an installed deckland with
# find_package and uses only the public on-board API (deckland::onboard).
#   cmake -S examples/plan_one_landing -B build-example -DCMAKE_PREFIX_PATH=<prefix>
#   build-example/plan_one_landing <prefix>/share/deckland/data/vrx_wamv_deck_states.csv
cmake_minimum_required(VERSION 3.25)
project(plan_one_landing LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

find_package(deckland 0.1 REQUIRED COMPONENTS onboard)

add_executable(plan_one_landing main.cpp)
target_link_libraries(plan_one_landing PRIVATE deckland::onboard)
target_compile_options(plan_one_landing PRIVATE -Wall -Wextra -Werror)
