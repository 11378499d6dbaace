cmake_minimum_required(VERSION 3.10)
project(entropy_explorer)

# The checkout itself. The Makefile's workspace links the package in item by item (a link to the
# whole checkout would contain the workspace, and rosrun's `find -L` would report a file system
# loop), so ${CMAKE_CURRENT_SOURCE_DIR}/.. is the workspace's src/, not the checkout's parent
# where ../shared lives; tests and benchmarks read files through this path.
get_filename_component(EE_SOURCE_DIR "${CMAKE_CURRENT_SOURCE_DIR}/package.xml" REALPATH)
get_filename_component(EE_SOURCE_DIR "${EE_SOURCE_DIR}" DIRECTORY)

if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
add_compile_options(-Wall -Wextra -Wpedantic -Wshadow -Wnon-virtual-dtor)
option(BUILD_BENCHMARKS "Build the Google Benchmark programs in bench/" OFF)

set(ROS_DEPS
  roscpp nodelet pluginlib std_msgs std_srvs geometry_msgs sensor_msgs nav_msgs
  visualization_msgs rosgraph_msgs tf2 tf2_ros tf2_eigen tf2_geometry_msgs message_filters rosbag)
find_package(catkin REQUIRED COMPONENTS ${ROS_DEPS} message_generation)
find_package(Eigen3 REQUIRED)
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs)
find_package(octomap REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(Ceres REQUIRED)
if(NOT YAML_CPP_LIBRARIES)
  set(YAML_CPP_LIBRARIES yaml-cpp)
endif()

file(GLOB MSG_FILES RELATIVE ${CMAKE_CURRENT_SOURCE_DIR}/msg ${CMAKE_CURRENT_SOURCE_DIR}/msg/*.msg)
file(GLOB SRV_FILES RELATIVE ${CMAKE_CURRENT_SOURCE_DIR}/srv ${CMAKE_CURRENT_SOURCE_DIR}/srv/*.srv)
add_message_files(FILES ${MSG_FILES})
add_service_files(FILES ${SRV_FILES})
generate_messages(DEPENDENCIES std_msgs geometry_msgs)

catkin_package(
  INCLUDE_DIRS include
  LIBRARIES entropy_explorer_core entropy_explorer_ros entropy_explorer_nodelets
  CATKIN_DEPENDS ${ROS_DEPS} message_runtime)

# ---- ROS-free core: STL, Eigen, OpenCV, OctoMap, yaml-cpp, Ceres only --------------------------------
file(GLOB_RECURSE CORE_SOURCES CONFIGURE_DEPENDS src/core/*.cpp)
add_library(entropy_explorer_core ${CORE_SOURCES})
target_include_directories(entropy_explorer_core PUBLIC include)
target_include_directories(entropy_explorer_core SYSTEM PUBLIC
  ${EIGEN3_INCLUDE_DIR} ${OpenCV_INCLUDE_DIRS} ${OCTOMAP_INCLUDE_DIRS})
target_link_libraries(entropy_explorer_core PUBLIC ${OpenCV_LIBS} ${OCTOMAP_LIBRARIES} ${YAML_CPP_LIBRARIES}
  Ceres::ceres)
set_target_properties(entropy_explorer_core PROPERTIES POSITION_INDEPENDENT_CODE ON)

# ---- ROS conversions and parameter loading --------------------------------------------------------
file(GLOB ROS_SOURCES CONFIGURE_DEPENDS src/ros/*.cpp)
add_library(entropy_explorer_ros ${ROS_SOURCES})
target_include_directories(entropy_explorer_ros PUBLIC include)
target_include_directories(entropy_explorer_ros SYSTEM PUBLIC ${catkin_INCLUDE_DIRS})
target_link_libraries(entropy_explorer_ros PUBLIC entropy_explorer_core ${catkin_LIBRARIES})
add_dependencies(entropy_explorer_ros ${PROJECT_NAME}_generate_messages_cpp ${catkin_EXPORTED_TARGETS})

# ---- The one nodelet plugin library -----------------------------------------------------------------
file(GLOB NODELET_SOURCES CONFIGURE_DEPENDS src/nodelets/*.cpp)
if(NODELET_SOURCES)
  add_library(entropy_explorer_nodelets ${NODELET_SOURCES})
  target_link_libraries(entropy_explorer_nodelets entropy_explorer_ros)
  install(TARGETS entropy_explorer_nodelets LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION})
endif()

# ---- Command-line tools: src/tools/<name>.cpp -> rosrun entropy_explorer <name> -------------------
file(GLOB TOOL_SOURCES CONFIGURE_DEPENDS src/tools/*.cpp)
foreach(tool_source ${TOOL_SOURCES})
  get_filename_component(tool ${tool_source} NAME_WE)
  add_executable(${tool} ${tool_source})
  target_link_libraries(${tool} entropy_explorer_ros)
endforeach()

install(TARGETS entropy_explorer_core entropy_explorer_ros
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
install(DIRECTORY include/ DESTINATION ${CATKIN_GLOBAL_INCLUDE_DESTINATION})
install(DIRECTORY launch config rviz DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})
install(FILES nodelet_plugins.xml DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})

# ---- Test support: oracles shared by the tests and the benchmarks (test/support/*.cpp) -------------
if(CATKIN_ENABLE_TESTING OR BUILD_BENCHMARKS)
  file(GLOB TEST_SUPPORT_SOURCES CONFIGURE_DEPENDS test/support/*.cpp)
  add_library(entropy_explorer_test_support STATIC ${TEST_SUPPORT_SOURCES})
  target_include_directories(entropy_explorer_test_support PUBLIC test)
  target_link_libraries(entropy_explorer_test_support PUBLIC entropy_explorer_core)
endif()

# ---- Tests --------------------------------------------------------------------------------------------
if(CATKIN_ENABLE_TESTING)
  # One gtest program per core area: test/core/<area>/*_test.cpp -> test_core_<area>.
  file(GLOB CORE_TEST_AREAS LIST_DIRECTORIES true ${CMAKE_CURRENT_SOURCE_DIR}/test/core/*)
  foreach(area_dir ${CORE_TEST_AREAS})
    if(IS_DIRECTORY ${area_dir})
      get_filename_component(area ${area_dir} NAME)
      file(GLOB area_tests CONFIGURE_DEPENDS ${area_dir}/*_test.cpp)
      if(area_tests)
        catkin_add_gtest(test_core_${area} ${area_tests}
          WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR})
        target_link_libraries(test_core_${area} entropy_explorer_core entropy_explorer_test_support
          gtest_main)
        target_compile_definitions(test_core_${area} PRIVATE
          EE_SOURCE_DIR="${EE_SOURCE_DIR}")
      endif()
    endif()
  endforeach()

  file(GLOB ROS_TESTS CONFIGURE_DEPENDS test/ros/*_test.cpp)
  if(ROS_TESTS)
    catkin_add_gtest(test_ros ${ROS_TESTS} WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR})
    target_link_libraries(test_ros entropy_explorer_ros gtest_main)
    target_compile_definitions(test_ros PRIVATE EE_SOURCE_DIR="${EE_SOURCE_DIR}")
  endif()

  # Python unit tests of scripts/: test/scripts/<name>_test.py, no ROS master; rosunit writes the
  # xunit file that catkin_test_results reads. The command is one string, as catkin_add_gtest
  # passes it: run_tests.py runs each of its arguments as a separate shell command.
  file(GLOB SCRIPT_TESTS CONFIGURE_DEPENDS test/scripts/*_test.py)
  foreach(script_test ${SCRIPT_TESTS})
    get_filename_component(script_test_name ${script_test} NAME_WE)
    set(script_test_xml ${CATKIN_TEST_RESULTS_DIR}/${PROJECT_NAME}/pyunit-${script_test_name}.xml)
    catkin_run_tests_target("pyunit" ${script_test_name} "pyunit-${script_test_name}.xml"
      COMMAND "${PYTHON_EXECUTABLE} ${script_test} --gtest_output=xml:${script_test_xml}"
      WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR})
  endforeach()

  find_package(rostest REQUIRED)
  # C++ checker nodes for rostests: test/rostest/<name>_checker.cpp -> <name>_checker.
  file(GLOB CHECKER_SOURCES CONFIGURE_DEPENDS test/rostest/*_checker.cpp)
  foreach(checker_source ${CHECKER_SOURCES})
    get_filename_component(checker ${checker_source} NAME_WE)
    add_executable(${checker} EXCLUDE_FROM_ALL ${checker_source})
    target_link_libraries(${checker} entropy_explorer_ros ${GTEST_LIBRARIES} gtest pthread)
    add_dependencies(tests ${checker})
  endforeach()
  file(GLOB ROSTESTS CONFIGURE_DEPENDS test/rostest/*.test)
  foreach(rostest_file ${ROSTESTS})
    add_rostest(${rostest_file})
  endforeach()
endif()

# ---- Benchmarks: bench/<concept>_bench.cpp -> <concept>_bench -----------------------------------------
if(BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
  file(GLOB BENCH_SOURCES CONFIGURE_DEPENDS bench/*_bench.cpp)
  foreach(bench_source ${BENCH_SOURCES})
    get_filename_component(bench ${bench_source} NAME_WE)
    add_executable(${bench} ${bench_source})
    target_link_libraries(${bench} entropy_explorer_core entropy_explorer_test_support
      benchmark::benchmark)
    target_compile_definitions(${bench} PRIVATE EE_SOURCE_DIR="${EE_SOURCE_DIR}")
  endforeach()
endif()
