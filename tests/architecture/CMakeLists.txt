# The stages follow docs/architecture.md (include_graph_test.py's docstring).
find_program(QLCC_ARCHITECTURE_PYTHON python3 PATHS /usr/bin NO_DEFAULT_PATH)
qlcc_require(QLCC_ARCHITECTURE_PYTHON python3 "python3 (/usr/bin/python3)")
add_test(NAME architecture.include_graph
  COMMAND ${QLCC_ARCHITECTURE_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/include_graph_test.py ${PROJECT_SOURCE_DIR})
set_tests_properties(architecture.include_graph PROPERTIES LABELS "unit")
