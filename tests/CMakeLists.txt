add_executable(volskin_tests placeholder.cpp)
