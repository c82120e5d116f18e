# The fleet command: exit codes and the output of the subcommands that need no data.
add_test(NAME cli.version COMMAND fleet_cli --version)
set_tests_properties(cli.version PROPERTIES
  PASS_REGULAR_EXPRESSION "^fleet ${PROJECT_VERSION}\nbackends: sequential")
add_test(NAME cli.version_command COMMAND fleet_cli version)
set_tests_properties(cli.version_command PROPERTIES
  PASS_REGULAR_EXPRESSION "^fleet ${PROJECT_VERSION}\n")
add_test(NAME cli.help COMMAND fleet_cli --help)
set_tests_properties(cli.help PROPERTIES PASS_REGULAR_EXPRESSION "usage: fleet <command>")
# A small volume keeps the sanitizer builds quick; the output goes to the build tree.
add_test(NAME cli.demo COMMAND fleet_cli demo --size 48 -o ${CMAKE_CURRENT_BINARY_DIR}/demo.ply)
set_tests_properties(cli.demo PROPERTIES PASS_REGULAR_EXPRESSION "triangles.*wrote")

# Usage errors must exit with status 2 and say what was wrong.
foreach(case IN ITEMS unknown none)
  if(case STREQUAL "unknown")
    set(args no-such-command)
    set(expect "unknown command 'no-such-command'")
  else()
    set(args "")
    set(expect "usage: fleet")
  endif()
  add_test(NAME cli.usage_error_${case}
    COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:fleet_cli> "-DARGS=${args}" "-DEXPECT_STATUS=2"
            "-DEXPECT_OUTPUT=${expect}" -P ${CMAKE_CURRENT_SOURCE_DIR}/expect_exit.cmake)
endforeach()
