#headless perspective pictures(Mesa 's surfaceless EGL, software rasteriser): the report' s map
#beside the true scene
rgbdlab_add_library(evaluation_render SOURCES headless_gl.cpp map_picture.cpp DEPS rgbdlab::core
                        Eigen3::Eigen PRIVATE_DEPS OpenGL::OpenGL OpenGL::EGL opencv_imgproc)
