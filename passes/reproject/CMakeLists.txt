fg_add_pass_family(NAME reproject SCHEMA reproject.cpp)
