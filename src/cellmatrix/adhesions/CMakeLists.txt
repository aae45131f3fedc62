# Focal adhesions (thesis ch. 4): force build-up on the nodes, catch–slip integrin clusters on
# the sites, the per-cell integrin pool. Reads the CPM state and the substrate's stiffness
# diagonal; writes the "adhesion_size" field.
add_library(cellmatrix_adhesions STATIC focal_adhesion_model.cpp)
target_link_libraries(cellmatrix_adhesions PUBLIC cellmatrix_cpm cellmatrix_substrate)
# std::sqrt without errno: the sub-step's square root is then one instruction instead of a
# test and a libm call, and its loop vectorizes. The values are the same (IEEE square root);
# only errno is no longer set for a negative argument, which the code never passes.
target_compile_options(cellmatrix_adhesions PRIVATE -fno-math-errno)
cellmatrix_add_test(adhesions_test LABEL fast SOURCES focal_adhesion_model_test.cpp
                    LIBS cellmatrix_adhesions)
