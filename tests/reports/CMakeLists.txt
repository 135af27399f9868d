# the report generator's Python (reports/), by Python's unittest
find_package(Python3 REQUIRED COMPONENTS Interpreter)
add_test(NAME paper_claims_test
         COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/paper_claims_test.py)
add_test(NAME paper000_claims_test
         COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/paper000_claims_test.py)
