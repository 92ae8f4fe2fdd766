# Embeds dsl-spec/qlc-theory.md into qlcc_report at build time (included from
# compiler/CMakeLists.txt), like the codegen templates (codegen/embed_files.cmake):
# report.md links its formulas to sections of that page, and `qlcc compile`
# writes the page beside report.md, so an installed qlcc must carry the page
# it was built with instead of reading the source tree at run time.
set(QLCC_THEORY_PAGE ${PROJECT_SOURCE_DIR}/dsl-spec/qlc-theory.md)
set(QLCC_THEORY_PAGE_OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/report_theory_page_data.cc)
add_custom_command(
  OUTPUT ${QLCC_THEORY_PAGE_OUTPUT}
  COMMAND ${CMAKE_COMMAND} "-DOUTPUT=${QLCC_THEORY_PAGE_OUTPUT}" "-DINPUT=${QLCC_THEORY_PAGE}"
          -P ${CMAKE_CURRENT_LIST_DIR}/embed_theory_page_script.cmake
  DEPENDS ${QLCC_THEORY_PAGE} ${CMAKE_CURRENT_LIST_DIR}/embed_theory_page_script.cmake
  COMMENT "Embedding dsl-spec/qlc-theory.md"
  VERBATIM)
target_sources(qlcc_report PRIVATE ${QLCC_THEORY_PAGE_OUTPUT})
