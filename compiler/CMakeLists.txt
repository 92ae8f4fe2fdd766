# One static library per pipeline stage (docs/architecture.md), each linking
# exactly the stages and third-party libraries it uses: PUBLIC where a public
# header of the stage includes them, PRIVATE otherwise. Sources are the
# stage folder's *.cc. Every stage is also known as qlcc::<stage>.
function(qlcc_stage stage)
  cmake_parse_arguments(PARSE_ARGV 1 ARG "" "" "PUBLIC;PRIVATE")
  file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${stage}/*.cc)
  add_library(qlcc_${stage} STATIC ${sources})
  add_library(qlcc::${stage} ALIAS qlcc_${stage})
  target_include_directories(qlcc_${stage} PUBLIC ${PROJECT_SOURCE_DIR})
  target_link_libraries(qlcc_${stage} PUBLIC ${ARG_PUBLIC} PRIVATE ${ARG_PRIVATE})
endfunction()

qlcc_stage(lti PUBLIC Eigen3::Eigen PRIVATE fmt::fmt qlcc_slicot)
# The versions of the numerical libraries qlcc is built against, as
# lti/numerical_libraries.h reports them.
qlcc_package_version("${QLCC_REFERENCE_BLAS}" blas_version)
qlcc_package_version("${SLICOT_LIBRARY}" slicot_version)
find_library(QLCC_MUMPS_LIBRARY dmumps_seq)
qlcc_package_version("${QLCC_MUMPS_LIBRARY}" mumps_version)
find_library(QLCC_IPOPT_LIBRARY ipopt HINTS ${IPOPT_LIBRARY_DIRS})
qlcc_package_version("${QLCC_IPOPT_LIBRARY}" ipopt_version)
set_source_files_properties(${CMAKE_CURRENT_SOURCE_DIR}/lti/numerical_libraries.cc PROPERTIES COMPILE_DEFINITIONS
  "QLCC_BLAS_VERSION=\"${blas_version}\";QLCC_SLICOT_VERSION=\"${slicot_version}\";QLCC_MUMPS_VERSION=\"${mumps_version}\";QLCC_IPOPT_VERSION=\"${ipopt_version}\"")
qlcc_stage(spec PUBLIC qlcc::lti nlohmann_json::nlohmann_json PRIVATE PkgConfig::GINAC fmt::fmt)
qlcc_stage(qlc PUBLIC qlcc::spec qlcc::lti nlohmann_json::nlohmann_json PRIVATE fmt::fmt PkgConfig::IPOPT)
qlcc_stage(controller PUBLIC qlcc::spec Eigen3::Eigen)
qlcc_stage(verify PUBLIC qlcc::controller qlcc::qlc qlcc::spec qlcc::lti PRIVATE fmt::fmt)
qlcc_stage(design PUBLIC qlcc::verify qlcc::controller qlcc::qlc qlcc::spec qlcc::lti PRIVATE fmt::fmt)
qlcc_stage(codegen PUBLIC qlcc::controller qlcc::spec qlcc::lti nlohmann_json::nlohmann_json
           PRIVATE fmt::fmt qlcc_mustache)
target_compile_definitions(qlcc_codegen PRIVATE QLCC_VERSION="${PROJECT_VERSION}")
# Templates and runtime headers embedded into the library (codegen owns them).
include(${CMAKE_CURRENT_SOURCE_DIR}/codegen/embed_files.cmake)
qlcc_stage(report PUBLIC qlcc::design qlcc::codegen qlcc::verify qlcc::qlc qlcc::spec nlohmann_json::nlohmann_json
           PRIVATE fmt::fmt PkgConfig::PLPLOT)
target_compile_definitions(qlcc_report PRIVATE QLCC_VERSION="${PROJECT_VERSION}")
# The theory page report.md links to, embedded (report owns it).
include(${CMAKE_CURRENT_SOURCE_DIR}/report/embed_theory_page.cmake)

qlcc_stage(driver PUBLIC qlcc::report qlcc::codegen qlcc::design qlcc::verify qlcc::spec
           PRIVATE fmt::fmt nlohmann_json::nlohmann_json)

file(GLOB cli_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cli/*.cc)
add_executable(qlcc ${cli_sources})
target_link_libraries(qlcc PRIVATE qlcc::driver qlcc::report qlcc::codegen qlcc::design qlcc::verify qlcc::qlc
                      qlcc::spec fmt::fmt nlohmann_json::nlohmann_json)
target_compile_definitions(qlcc PRIVATE QLCC_VERSION="${PROJECT_VERSION}")
