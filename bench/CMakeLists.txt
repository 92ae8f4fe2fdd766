# Benchmarks (Google Benchmark); `make bench` builds and runs them. Not part of
# the test suite: timings on a shared 2-core machine are noisy.
file(GLOB bench_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_bench.cc)
add_executable(qlcc_bench ${bench_sources})
target_link_libraries(qlcc_bench PRIVATE qlcc_report benchmark::benchmark_main)
