# cli: the twtlkit executable. Only parses flags, reads and writes files, renders diagnostics.
add_executable(twtlkit
  main.cpp
  io.cpp
  dfa_command.cpp
  check_command.cpp
  monitor_command.cpp
  verify_command.cpp bound_command.cpp audit_command.cpp export_command.cpp
)
target_include_directories(twtlkit PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(twtlkit PRIVATE
  twtlkit::logic twtlkit::automata twtlkit::mdp twtlkit::verify twtlkit::alloc
  CLI11::CLI11 nlohmann_json::nlohmann_json fmt::fmt twtlkit_warnings)
target_compile_features(twtlkit PRIVATE cxx_std_20)
