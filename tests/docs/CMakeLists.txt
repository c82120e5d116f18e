# Every relative link in README.md, CONTRIBUTING.md and docs/ resolves to a file and a heading.
find_package(Python3 COMPONENTS Interpreter QUIET)
if(Python3_Interpreter_FOUND)
  add_test(NAME docs.links_resolve
    COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/scripts/check_doc_links.py ${PROJECT_SOURCE_DIR})
endif()
