# Embeds codegen-templates/* and runtime/qlcc_fixed.h into qlcc_codegen at
# build time (included from compiler/CMakeLists.txt). An installed qlcc then
# needs no template folder next to it, and the templates a binary renders are
# exactly those it was built and tested with. Regenerated when a template
# changes (DEPENDS), and the file list is re-globbed when one is added.
file(GLOB QLCC_EMBEDDED_INPUTS CONFIGURE_DEPENDS
  ${PROJECT_SOURCE_DIR}/codegen-templates/*.mustache
  ${PROJECT_SOURCE_DIR}/codegen-templates/*.json)
list(APPEND QLCC_EMBEDDED_INPUTS ${PROJECT_SOURCE_DIR}/runtime/qlcc_fixed.h)
set(QLCC_EMBEDDED_OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/codegen_embedded_files.cc)
add_custom_command(
  OUTPUT ${QLCC_EMBEDDED_OUTPUT}
  COMMAND ${CMAKE_COMMAND} "-DOUTPUT=${QLCC_EMBEDDED_OUTPUT}" "-DINPUTS=${QLCC_EMBEDDED_INPUTS}"
          -P ${CMAKE_CURRENT_LIST_DIR}/embed_files_script.cmake
  DEPENDS ${QLCC_EMBEDDED_INPUTS} ${CMAKE_CURRENT_LIST_DIR}/embed_files_script.cmake
  COMMENT "Embedding codegen templates and runtime headers"
  VERBATIM)
target_sources(qlcc_codegen PRIVATE ${QLCC_EMBEDDED_OUTPUT})
