# The scene-file fuzzer (libFuzzer + ASan + UBSan; clang only). Configure a
# separate build with -DCMAKE_CXX_COMPILER=clang++ -DPARTICLEBOX_FUZZ=ON;
# scripts/fuzz does that and runs it for a bounded time.
add_executable(fuzz_scene fuzz_scene.cpp)
target_compile_options(fuzz_scene PRIVATE -fsanitize=fuzzer,address,undefined)
target_link_options(fuzz_scene PRIVATE -fsanitize=fuzzer,address,undefined)
target_link_libraries(fuzz_scene PRIVATE pbcore)
