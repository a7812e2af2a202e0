# Host port of the engine: the pthread cluster (8 cores, 64 KB L1, memcpy DMA) and the scout-nn
# command line (build/<preset>/bin/scout-nn).
find_package(Threads REQUIRED)
add_library(nn_port_host STATIC nn_cluster_host.c)
target_link_libraries(nn_port_host PUBLIC nn Threads::Threads)

# PNG input through OpenCV imgcodecs when its headers and library are installed (Debian
# libopencv-imgcodecs-dev has no CMake config, so look for the files).
find_path(SCOUT_OPENCV_INCLUDE opencv2/imgcodecs.hpp PATH_SUFFIXES opencv4)
find_library(SCOUT_OPENCV_IMGCODECS opencv_imgcodecs)
find_library(SCOUT_OPENCV_CORE opencv_core)
if(SCOUT_OPENCV_INCLUDE AND SCOUT_OPENCV_IMGCODECS AND SCOUT_OPENCV_CORE)
  set(png_source nn_image_png.cpp)
else()
  set(png_source nn_image_nopng.c)
endif()
add_executable(scout-nn scout_nn.c nn_image.c ${png_source})
target_include_directories(scout-nn PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(scout-nn PRIVATE nn_app nn_port_host m)
if(png_source STREQUAL "nn_image_png.cpp")
  target_include_directories(scout-nn PRIVATE ${SCOUT_OPENCV_INCLUDE})
  target_link_libraries(scout-nn PRIVATE ${SCOUT_OPENCV_IMGCODECS} ${SCOUT_OPENCV_CORE})
endif()
