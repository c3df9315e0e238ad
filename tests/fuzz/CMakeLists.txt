# libFuzzer targets (clang): the formula parser, the scene-file loader, the .jsurf importer, the
# surf script interpreter with its plane curves.
# scripts/test-sanitizers runs each for a bounded time on its seed corpus in corpus/.
foreach(target fuzz_formula fuzz_scene fuzz_jsurf fuzz_surf)
  add_executable(${target} ${target}.cpp)
  target_link_libraries(${target} PRIVATE surfcast_core)
  target_link_options(${target} PRIVATE -fsanitize=fuzzer)
  surfcast_warnings(${target})
endforeach()
