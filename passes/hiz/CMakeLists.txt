fg_add_pass_family(NAME hiz SCHEMA hiz.cpp)
