add_executable(eco-eval main.cpp)
target_link_libraries(eco-eval PRIVATE eco_eval CLI11::CLI11)
target_compile_definitions(eco-eval PRIVATE
                           ECO_DEFAULT_EVAL_CONFIG="${CMAKE_SOURCE_DIR}/configs/eval/default.yaml")
install(TARGETS eco-eval)
