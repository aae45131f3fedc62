add_library(cellmatrix_io STATIC base64.cpp csv_grid.cpp csv_reader.cpp atomic_file.cpp csv_writer.cpp png_writer.cpp frame_renderer.cpp vti_writer.cpp vti_reader.cpp svg_plot.cpp text_renderer.cpp mcs_files.cpp)
target_link_libraries(cellmatrix_io PUBLIC cellmatrix_core PNG::PNG fmt::fmt
                      PRIVATE pugixml::pugixml ZLIB::ZLIB Freetype::Freetype)
cellmatrix_add_test(io_test LABEL fast SOURCES io_test.cpp LIBS cellmatrix_io)
cellmatrix_add_test(vti_reader_test LABEL fast SOURCES vti_reader_test.cpp LIBS cellmatrix_io)
cellmatrix_add_test(svg_plot_test LABEL fast SOURCES svg_plot_test.cpp LIBS cellmatrix_io)
cellmatrix_add_test(text_renderer_test LABEL fast SOURCES text_renderer_test.cpp LIBS cellmatrix_io)
