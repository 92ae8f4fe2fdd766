# Report checks that run outside C++: report.json against the JSON Schema
# (python3-jsonschema of Debian's /usr/bin/python3), the SVG plots parsed as
# XML and rendered to PNG by rsvg-convert (librsvg2-bin), and byte-identical
# output across two processes. The sample report is the compile of
# tests/unit/report/sample_report.h, written by report_sample_writer.
# Label e2e: the Release pass only (the sanitizer pass does not build them).
if(QLCC_SANITIZE)
  return()
endif()
find_program(QLCC_SYSTEM_PYTHON python3 PATHS /usr/bin NO_DEFAULT_PATH)
qlcc_require(QLCC_SYSTEM_PYTHON python3-jsonschema "/usr/bin/python3 (with python3-jsonschema)")
find_program(QLCC_RSVG_CONVERT rsvg-convert)
qlcc_require(QLCC_RSVG_CONVERT librsvg2-bin "rsvg-convert")

add_executable(report_sample_writer write_sample_report.cc)
target_link_libraries(report_sample_writer PRIVATE qlcc::driver)

set(out ${CMAKE_CURRENT_BINARY_DIR}/sample)
set(check ${CMAKE_CURRENT_SOURCE_DIR}/check_report.py)
add_test(NAME report_sample_write COMMAND report_sample_writer ${out}/first)
add_test(NAME report_sample_write_again COMMAND report_sample_writer ${out}/second)
add_test(NAME report_infeasible_write COMMAND report_sample_writer ${out}/infeasible infeasible)
add_test(NAME report_unmeasured_write COMMAND report_sample_writer ${out}/unmeasured unmeasured)
set_tests_properties(report_sample_write report_sample_write_again report_infeasible_write report_unmeasured_write
  PROPERTIES FIXTURES_SETUP report_sample LABELS e2e)

add_test(NAME report_json_schema
  COMMAND ${QLCC_SYSTEM_PYTHON} ${check} schema ${PROJECT_SOURCE_DIR}/dsl-spec/report.schema.json
          ${out}/first ${out}/infeasible ${out}/unmeasured)
add_test(NAME report_svg_well_formed COMMAND ${QLCC_SYSTEM_PYTHON} ${check} svg ${out}/first)
add_test(NAME report_svg_to_png COMMAND ${QLCC_SYSTEM_PYTHON} ${check} png ${QLCC_RSVG_CONVERT} ${out}/first)
# The check of the labels' positions fails on bad copies of a plot.
add_test(NAME report_svg_label_check_catches
  COMMAND ${QLCC_SYSTEM_PYTHON} ${check} png-catches ${QLCC_RSVG_CONVERT} ${out}/first)
add_test(NAME report_deterministic COMMAND ${QLCC_SYSTEM_PYTHON} ${check} same ${out}/first ${out}/second)
add_test(NAME report_links_resolve COMMAND ${QLCC_SYSTEM_PYTHON} ${check} links ${out}/first ${out}/infeasible)
# The Code section without the cross compiler: the sizes say why they are
# missing, and the bound reads 2 (w M + s R + F) with the q15 constants of
# compiler/codegen/step_cost.h (w = 13, s = 24, F = 12) and the sample's
# R = 4 rows (u and the three states of the second-order servo).
add_test(NAME report_code_unmeasured COMMAND ${CMAKE_COMMAND} -E cat ${out}/unmeasured/report.md)
set_tests_properties(report_code_unmeasured PROPERTIES PASS_REGULAR_EXPRESSION
  "\\| multiply-accumulates per step \\(M\\) \\| [0-9]+ \\|[^\n]*\n\\| rows stored per step \\(R: u and the states\\) \\| 4 \\|[^\n]*\n\\| instruction bound per step \\| 2 \\(w M \\+ s R \\+ F\\) = 2 \\(13 x [0-9]+ \\+ 24 x 4 \\+ 12\\) = [0-9]+;[^\n]*\n\\| Cortex-M4 `.text` / `.data` / `.bss` \\| not measured: qlcc-no-such-compiler not found \\|")
set_tests_properties(report_json_schema report_svg_well_formed report_svg_to_png report_svg_label_check_catches
  report_deterministic
  report_links_resolve report_code_unmeasured
  PROPERTIES FIXTURES_REQUIRED report_sample LABELS e2e)
