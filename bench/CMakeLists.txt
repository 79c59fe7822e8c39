add_executable(pdshell_bench kernel_bench.cpp)
target_link_libraries(pdshell_bench PRIVATE pdshell_lib benchmark::benchmark)
add_executable(pdshell_stream stream.cpp)
target_link_libraries(pdshell_stream PRIVATE OpenMP::OpenMP_CXX)
