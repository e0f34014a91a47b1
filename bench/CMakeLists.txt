# Google Benchmark programs; run them from the build tree (see README "Performance").
function(twtlkit_bench name)
  cmake_parse_arguments(B "" "" "SOURCES;DEPS" ${ARGN})
  add_executable(${name} ${B_SOURCES})
  target_link_libraries(${name} PRIVATE ${B_DEPS} benchmark::benchmark twtlkit_warnings)
  target_compile_features(${name} PRIVATE cxx_std_20)
endfunction()
# One twtlkit_bench() per module, added as the modules land.
twtlkit_bench(mdp_bench SOURCES mdp_bench.cpp DEPS twtlkit::mdp)
target_compile_definitions(mdp_bench PRIVATE TWTLKIT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
twtlkit_bench(automata_bench SOURCES automata_bench.cpp DEPS twtlkit::automata twtlkit::logic)
twtlkit_bench(verify_bench SOURCES verify_bench.cpp DEPS twtlkit::verify twtlkit::mdp twtlkit::automata)
target_compile_definitions(verify_bench PRIVATE TWTLKIT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
twtlkit_bench(alloc_bench SOURCES alloc_bench.cpp DEPS twtlkit::alloc)
