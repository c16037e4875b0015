add_executable(eco-report main.cpp)
target_link_libraries(eco-report PRIVATE eco_report CLI11::CLI11)
target_compile_definitions(
  eco-report PRIVATE ECO_PAPER_TABLE="${CMAKE_SOURCE_DIR}/configs/report/paper-table1.yaml"
                     ECO_PLOTS_SCRIPT="${CMAKE_CURRENT_SOURCE_DIR}/plots.py")
install(TARGETS eco-report)
