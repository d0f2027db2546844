# The gait viewer (animation.html) in headless Chromium: the drawn state at
# two times through the URL hash, and two screenshots. Skipped (exit 77)
# where Chromium is not installed; CI installs it.
find_package(Python3 COMPONENTS Interpreter)
if(Python3_Interpreter_FOUND)
  add_test(NAME browser_viewer
    COMMAND Python3::Interpreter ${CMAKE_CURRENT_SOURCE_DIR}/viewer_browser_test.py
      --hoptune $<TARGET_FILE:hoptune>
      --source ${PROJECT_SOURCE_DIR}
      --work ${CMAKE_CURRENT_BINARY_DIR}/viewer)
  set_tests_properties(browser_viewer PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 900)
else()
  message(STATUS "hoptune: no python3, the browser_viewer test is not registered")
endif()
