# The layering of README "Architecture": every #include of mesher/, adapt/, io/ and fe_bridge/
# within the folders allowed for it (and the checker itself finds planted violations).
add_test(NAME architecture_includes COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/check_rooms.py ${PROJECT_SOURCE_DIR})
add_test(NAME architecture_checker_self_test COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/check_rooms.py --self-test)
