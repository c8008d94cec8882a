fg_add_pass_family(NAME dof SCHEMA dof.cpp)
