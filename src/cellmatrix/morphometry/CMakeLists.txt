# Measurements (thesis §2.4.4, §3.5, §6.4.4, §6.5.1; model-spec §8): pure functions over the
# lattice, cell tables, tracks and fields. Boost (header-only): Geometry for the convex hull,
# Math for Student-t quantiles.
find_package(Boost 1.74 REQUIRED)
add_library(cellmatrix_morphometry STATIC
            adhesion_histogram.cpp alignment.cpp compactness.cpp contacts.cpp energy_ledger.cpp
            image.cpp linear_fit.cpp measures.cpp morphology.cpp motility.cpp orientation.cpp
            skeleton.cpp thickness.cpp)
target_link_libraries(cellmatrix_morphometry PUBLIC cellmatrix_cpm
                                             PRIVATE cellmatrix_adhesions Boost::headers)
cellmatrix_add_test(morphometry_test LABEL fast
                    SOURCES image_test.cpp compactness_test.cpp skeleton_test.cpp
                            thickness_test.cpp orientation_test.cpp motility_test.cpp
                            contacts_test.cpp alignment_test.cpp measures_test.cpp
                    LIBS cellmatrix_morphometry)
