# The installed package (cmake/Package.cmake): qlcc installed into a fresh
# prefix, and the firmware-style project in project/ configured against it
# from scratch, built, run, and rebuilt after an edit of its spec. How qlcc
# was built does not change what it installs, so the Release pass only
# (label toolchain: it builds the emitted C with the host compiler).
if(QLCC_SANITIZE)
  return()
endif()
find_program(QLCC_DEBIAN_PYTHON python3 PATHS /usr/bin NO_DEFAULT_PATH)
qlcc_require(QLCC_DEBIAN_PYTHON python3 "python3 (/usr/bin/python3)")
add_test(NAME cmake_package
  COMMAND ${QLCC_DEBIAN_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/cmake_package_test.py ${CMAKE_COMMAND} ${PROJECT_BINARY_DIR}
          ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/work ${CMAKE_GENERATOR})
set_tests_properties(cmake_package PROPERTIES LABELS toolchain TIMEOUT 120)
