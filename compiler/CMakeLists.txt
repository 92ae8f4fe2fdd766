# One static library per pipeline stage, in pipeline order; each links the one
# before it. Sources are picked up from the stage's folder.
set(QLCC_STAGES lti spec qlc design verify codegen report)
set(previous "")
foreach(stage IN LISTS QLCC_STAGES)
  file(GLOB stage_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${stage}/*.cc)
  if(stage_sources)
    add_library(qlcc_${stage} STATIC ${stage_sources})
    target_include_directories(qlcc_${stage} PUBLIC ${PROJECT_SOURCE_DIR})
    target_compile_definitions(qlcc_${stage} PUBLIC QLCC_VERSION="${PROJECT_VERSION}")
    target_link_libraries(qlcc_${stage} PUBLIC ${previous} Eigen3::Eigen fmt::fmt nlohmann_json::nlohmann_json)
  else()
    add_library(qlcc_${stage} INTERFACE)
    target_include_directories(qlcc_${stage} INTERFACE ${PROJECT_SOURCE_DIR})
    target_link_libraries(qlcc_${stage} INTERFACE ${previous} Eigen3::Eigen fmt::fmt nlohmann_json::nlohmann_json)
  endif()
  set(previous qlcc_${stage})
endforeach()

get_target_property(lti_type qlcc_lti TYPE)
if(lti_type STREQUAL "STATIC_LIBRARY")
  target_link_libraries(qlcc_lti PUBLIC qlcc_slicot)
endif()
get_target_property(spec_type qlcc_spec TYPE)
if(spec_type STREQUAL "STATIC_LIBRARY")
  target_link_libraries(qlcc_spec PUBLIC PkgConfig::GINAC)
endif()
get_target_property(qlc_type qlcc_qlc TYPE)
if(qlc_type STREQUAL "STATIC_LIBRARY")
  target_link_libraries(qlcc_qlc PUBLIC PkgConfig::IPOPT)
endif()
get_target_property(codegen_type qlcc_codegen TYPE)
if(codegen_type STREQUAL "STATIC_LIBRARY")
  target_link_libraries(qlcc_codegen PUBLIC qlcc_mustache)
  target_compile_definitions(qlcc_codegen PUBLIC
    QLCC_TEMPLATE_DIR="${PROJECT_SOURCE_DIR}/codegen-templates"
    QLCC_RUNTIME_DIR="${PROJECT_SOURCE_DIR}/runtime")
  # Templates and runtime headers embedded into the library (codegen owns it).
  include(${CMAKE_CURRENT_SOURCE_DIR}/codegen/embed_files.cmake)
endif()
get_target_property(report_type qlcc_report TYPE)
if(report_type STREQUAL "STATIC_LIBRARY")
  target_link_libraries(qlcc_report PUBLIC PkgConfig::PLPLOT)
  # The theory page report.md links to, embedded (report owns it).
  include(${CMAKE_CURRENT_SOURCE_DIR}/report/embed_theory_page.cmake)
endif()

file(GLOB cli_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cli/*.cc)
if(cli_sources)
  add_executable(qlcc ${cli_sources})
  target_link_libraries(qlcc PRIVATE qlcc_report)
endif()

# The design stage searches its speed parameter by simulating candidates with
# the verify stage (issue 4), and verify uses design's DiscreteController: a
# cycle of two static libraries, which CMake allows (it repeats them on the
# link line).
get_target_property(design_type qlcc_design TYPE)
get_target_property(verify_type qlcc_verify TYPE)
if(design_type STREQUAL "STATIC_LIBRARY" AND verify_type STREQUAL "STATIC_LIBRARY")
  target_link_libraries(qlcc_design PUBLIC qlcc_verify)
endif()
