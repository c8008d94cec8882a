fg_add_pass_family(NAME composite SCHEMA composite.cpp)
