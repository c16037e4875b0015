# The dashboard in a real browser: Debian's headless Chromium driven by playwright-core (npm, set
# up by `deploy/eco.sh install`) against eco-emission-monitor while a short DDS deployment runs.
add_test(NAME dashboard_browser
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/dashboard_browser.sh ${CMAKE_BINARY_DIR}
                 ${CMAKE_SOURCE_DIR})
set_tests_properties(dashboard_browser PROPERTIES LABELS browser TIMEOUT 300
                                                  ENVIRONMENT "${services_environment}")
