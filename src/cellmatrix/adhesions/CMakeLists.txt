# Focal adhesions (thesis ch. 4): force build-up on the nodes, catch–slip integrin clusters on
# the sites, the per-cell integrin pool. Reads the CPM state and the substrate's stiffness
# diagonal; writes the "adhesion_size" field.
add_library(cellmatrix_adhesions STATIC focal_adhesion_model.cpp)
target_link_libraries(cellmatrix_adhesions PUBLIC cellmatrix_cpm cellmatrix_substrate)
cellmatrix_add_test(adhesions_test LABEL fast SOURCES focal_adhesion_model_test.cpp
                    LIBS cellmatrix_adhesions)
