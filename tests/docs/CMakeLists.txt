# Every link and image of README.md and docs/*.md points inside the repository
# and resolves, anchors included (tools/check_links.py). The fixture bad.md
# breaks each rule once, so the check is shown to fail: it must exit 1 with
# exactly its ten problems; good.md holds the anchors GitHub makes of
# headings with code, duplicates and punctuation, and must pass.
find_package(Python3 COMPONENTS Interpreter)
if(Python3_Interpreter_FOUND)
  set(check_links ${PROJECT_SOURCE_DIR}/tools/check_links.py)
  set(fixtures ${CMAKE_CURRENT_SOURCE_DIR}/fixtures)
  add_test(NAME docs_links
    COMMAND Python3::Interpreter ${check_links} --root ${PROJECT_SOURCE_DIR})
  add_test(NAME docs_links_fixture_good
    COMMAND Python3::Interpreter ${check_links} --root ${PROJECT_SOURCE_DIR} ${fixtures}/good.md)
  add_test(NAME docs_links_fixture_bad_fails
    COMMAND Python3::Interpreter ${check_links} --root ${PROJECT_SOURCE_DIR} ${fixtures}/bad.md)
  set_tests_properties(docs_links_fixture_bad_fails PROPERTIES WILL_FAIL TRUE)
  add_test(NAME docs_links_fixture_bad_reasons
    COMMAND Python3::Interpreter ${check_links} --root ${PROJECT_SOURCE_DIR} ${fixtures}/bad.md)
  set_tests_properties(docs_links_fixture_bad_reasons PROPERTIES
    PASS_REGULAR_EXPRESSION "check_links: 1 file\\(s\\), 10 problem\\(s\\)")
else()
  message(STATUS "hoptune: no python3, the docs_links tests are not registered")
endif()
