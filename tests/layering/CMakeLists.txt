# The one-way direction of src/ (check_layers.cmake), and a fixture tree that
# breaks it, so that the check is shown to fail on a wrong include.
add_test(NAME layering.src_includes_point_down
  COMMAND ${CMAKE_COMMAND} -DSRC=${PROJECT_SOURCE_DIR}/src
          -P ${CMAKE_CURRENT_SOURCE_DIR}/check_layers.cmake)
add_test(NAME layering.upward_include_is_refused
  COMMAND ${CMAKE_COMMAND} -DSRC=${CMAKE_CURRENT_SOURCE_DIR}/bad_tree
          -P ${CMAKE_CURRENT_SOURCE_DIR}/check_layers.cmake)
set_tests_properties(layering.upward_include_is_refused PROPERTIES
  PASS_REGULAR_EXPRESSION "controller/law.h: #include \"sim/kenken_model.h\"")
