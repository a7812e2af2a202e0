# Host simulator (C++17): Box2D world, ToF / drone / estimator models, LCM link, metrics, pictures.
# Host only; SCOUT_BUILD_SIM=OFF skips it (the fuzz preset configures it for the room and
# STM32-node fuzzers, tests/fuzz, and builds only their sources).
if(NOT SCOUT_PLATFORM STREQUAL "host" OR NOT SCOUT_BUILD_SIM)
  return()
endif()

find_package(box2d 2.4 CONFIG REQUIRED)
find_package(nlohmann_json 3 CONFIG REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(LCM REQUIRED IMPORTED_TARGET lcm)
find_program(LCM_GEN lcm-gen REQUIRED)
find_package(Threads REQUIRED)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)

# Debian's libopencv-{core,imgproc,imgcodecs}-dev ship no CMake config and no opencv4.pc.
find_path(OPENCV_INCLUDE_DIR opencv2/core.hpp PATH_SUFFIXES opencv4 REQUIRED)
foreach(m core imgproc imgcodecs videoio)
  find_library(OPENCV_${m}_LIB opencv_${m} REQUIRED)
endforeach()
add_library(scout_opencv INTERFACE)
target_include_directories(scout_opencv SYSTEM INTERFACE ${OPENCV_INCLUDE_DIR})
target_link_libraries(scout_opencv INTERFACE ${OPENCV_videoio_LIB} ${OPENCV_imgcodecs_LIB}
                                             ${OPENCV_imgproc_LIB} ${OPENCV_core_LIB})

# LCM message types -> C++ headers at build time.
set(lcm_types mission_t sim_clock_t tof_t state_t setpoint_t camera_frame_t link_bytes_t)
set(lcm_out ${CMAKE_CURRENT_BINARY_DIR}/lcmgen)
set(lcm_srcs "")
set(lcm_hdrs "")
foreach(t ${lcm_types})
  list(APPEND lcm_srcs ${CMAKE_CURRENT_SOURCE_DIR}/lcm/${t}.lcm)
  list(APPEND lcm_hdrs ${lcm_out}/scout_lcm/${t}.hpp)
endforeach()
add_custom_command(
  OUTPUT ${lcm_hdrs}
  COMMAND ${CMAKE_COMMAND} -E make_directory ${lcm_out}
  COMMAND ${LCM_GEN} --cpp --cpp-std c++11 --cpp-hpath ${lcm_out} ${lcm_srcs}
  DEPENDS ${lcm_srcs}
  COMMENT "lcm-gen: scout_lcm message types"
  VERBATIM)
add_custom_target(scout_lcm_types DEPENDS ${lcm_hdrs})
add_library(scout_lcm INTERFACE)
add_dependencies(scout_lcm scout_lcm_types)
target_include_directories(scout_lcm SYSTEM INTERFACE ${lcm_out})
target_link_libraries(scout_lcm INTERFACE PkgConfig::LCM)

# Models and outputs that do not depend on the firmware.
add_library(scout_sim_core STATIC src/room.cpp src/world.cpp src/tof.cpp src/estimator.cpp
                                  src/metrics.cpp src/render.cpp src/bus.cpp
                                  src/quad_model.cpp src/cf_controller.cpp src/flow_deck.cpp
                                  src/quad_steps.cpp
                                  src/camera.cpp src/camera_model.cpp src/frame_render.cpp
                                  src/cmd_frame.cpp src/cmd_dataset.cpp src/frame_source.cpp
                                  src/room_gen.cpp src/cmd_genroom.cpp)
# sqrt without errno lets the per-pixel sensor loop vectorise (the results are identical).
set_source_files_properties(src/frame_render.cpp PROPERTIES COMPILE_OPTIONS -fno-math-errno)
target_include_directories(scout_sim_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(scout_sim_core PUBLIC box2d::box2d nlohmann_json::nlohmann_json scout_lcm
                                            scout_opencv Threads::Threads Eigen3::Eigen
                                            scout_common)

# The GAP8 node (gap8_accel's nn_detector on the host engine) and the GAP8 timing model.
add_library(scout_sim_gap8 STATIC src/gap8_node.cpp src/gap8_timing.cpp)
target_link_libraries(scout_sim_gap8 PUBLIC scout_sim_core nn_app nn_port_host)

if(NOT TARGET explore)
  message(WARNING "sim_host: the exploration library (target explore) is missing; "
                  "only the simulator models are built")
  return()
endif()

# The firmware node and the lockstep flight loop: the exploration library runs unchanged.
add_library(scout_sim STATIC src/stm32_node.cpp src/flight.cpp src/flight_nodes.cpp
                             src/flight_link.cpp src/flight_detector.cpp src/flight_media.cpp
                             src/detection.cpp src/sweep.cpp src/sweep_detection.cpp
                             src/cmd_replay.cpp src/faults.cpp src/faults_node.cpp
                             src/report.cpp src/soak.cpp src/cmd_soak.cpp src/qemu_node.cpp)
target_link_libraries(scout_sim PUBLIC scout_sim_core scout_sim_gap8 explore explore_pil)
# --node qemu: the processor-in-the-loop image of stm32_host/port/baremetal ("" when not built).
set_source_files_properties(src/qemu_node.cpp PROPERTIES
                            COMPILE_DEFINITIONS "SCOUT_PIL_IMAGE=\"${SCOUT_PIL_IMAGE}\"")

add_executable(scout-sim src/main_sim.cpp)
target_link_libraries(scout-sim PRIVATE scout_sim)
# The default detector's fallback location (models/ssd_100.bin of this source tree).
target_compile_definitions(scout-sim PRIVATE SCOUT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
if(TARGET scout_pil_image)
  add_dependencies(scout-sim scout_pil_image)
endif()
add_executable(scout-sim-steps src/main_steps.cpp)
target_link_libraries(scout-sim-steps PRIVATE scout_sim_core)
add_executable(scout-stm32-node src/main_stm32_node.cpp)
target_link_libraries(scout-stm32-node PRIVATE scout_sim)
