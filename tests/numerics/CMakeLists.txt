# The numbers do not depend on the system's BLAS/LAPACK
# (blas_lapack_pinned_test.py's docstring).
if(NOT TARGET qlcc)
  return()
endif()
find_program(QLCC_NUMERICS_PYTHON python3 PATHS /usr/bin NO_DEFAULT_PATH)
qlcc_require(QLCC_NUMERICS_PYTHON python3 "python3 (/usr/bin/python3)")
add_test(NAME numerics.blas_lapack_pinned
  COMMAND ${QLCC_NUMERICS_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/blas_lapack_pinned_test.py $<TARGET_FILE:qlcc>
          ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/work)
set_tests_properties(numerics.blas_lapack_pinned PROPERTIES LABELS e2e SKIP_RETURN_CODE 77 TIMEOUT 300)
