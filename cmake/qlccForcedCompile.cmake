# `qlcc compile SPEC -o OUTPUT_DIR --force` for qlcc_add_controller's FORCE:
#   cmake -DQLCC=<qlcc> -DSPEC=<spec.json> -DOUTPUT_DIR=<dir> -P qlccForcedCompile.cmake
# qlcc exits 1 both when it emitted the C of a design that fails verification
# (forced: what FORCE asks for) and when it could emit none (no controller
# exists, the arithmetic cannot be realized), the report then going to
# OUTPUT_DIR.failed/. Each run writes its folder's manifest first, so the
# newer manifest of the two folders tells which one this run wrote.
execute_process(COMMAND "${QLCC}" compile "${SPEC}" -o "${OUTPUT_DIR}" --force RESULT_VARIABLE status)
if(status EQUAL 0)
  return()
endif()
set(emitted "${OUTPUT_DIR}/.qlcc-output")
set(failed "${OUTPUT_DIR}.failed/.qlcc-output")
if(status EQUAL 1 AND EXISTS "${emitted}" AND NOT (EXISTS "${failed}" AND "${failed}" IS_NEWER_THAN "${emitted}"))
  return()
endif()
if(status EQUAL 1)
  message(FATAL_ERROR "qlcc compile ${SPEC} wrote no C: the reason is in ${OUTPUT_DIR}.failed/report.md")
endif()
message(FATAL_ERROR "qlcc compile ${SPEC} failed (exit status ${status})")
