# The documents against the code: the QoS table of docs/dds.md is the topic
# catalog's, and every reference in code and documents resolves inside the
# repository.
add_executable(docs_topic_table topic_table.cpp)
target_link_libraries(docs_topic_table PRIVATE suspension::topics)
suspension_warnings(docs_topic_table)
add_test(NAME docs_topic_table COMMAND docs_topic_table --check "${PROJECT_SOURCE_DIR}/docs/dds.md")

find_package(Python3 REQUIRED COMPONENTS Interpreter)
add_test(NAME docs_references
         COMMAND Python3::Interpreter "${CMAKE_CURRENT_SOURCE_DIR}/check_references.py" "${PROJECT_SOURCE_DIR}")
set_tests_properties(docs_topic_table docs_references PROPERTIES LABELS docs TIMEOUT 60)
