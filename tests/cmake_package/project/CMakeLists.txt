# A firmware-style project that uses an installed qlcc: find_package(qlcc)
# and qlcc_add_controller(), as the top-level README shows. Configure it
# with -DCMAKE_PREFIX_PATH=<qlcc's install prefix>; MAGLEV_SPEC selects the
# spec (its prefix must be maglev: main.c calls maglev_*).
cmake_minimum_required(VERSION 3.25)
project(qlcc_cmake_package_example LANGUAGES C)

find_package(qlcc REQUIRED)

set(MAGLEV_SPEC "${CMAKE_CURRENT_SOURCE_DIR}/../../../examples/maglev/maglev.json" CACHE FILEPATH
    "the spec of the maglev controller")
qlcc_add_controller(maglev_controller SPEC "${MAGLEV_SPEC}")

add_executable(maglev_demo main.c)
target_link_libraries(maglev_demo PRIVATE maglev_controller)
set_target_properties(maglev_demo PROPERTIES C_STANDARD 99 C_STANDARD_REQUIRED ON C_EXTENSIONS OFF)
