add_library(cellmatrix_init STATIC initialiser.cpp)
target_link_libraries(cellmatrix_init PUBLIC cellmatrix_cpm cellmatrix_io)
cellmatrix_add_test(init_test LABEL fast SOURCES initialiser_test.cpp
                    LIBS cellmatrix_init)
