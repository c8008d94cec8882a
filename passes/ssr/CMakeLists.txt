fg_add_pass_family(NAME ssr SCHEMA ssr.cpp)
