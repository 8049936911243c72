utm_library(utm_core utm)
target_include_directories(utm_core SYSTEM PUBLIC ${OCTOMAP_INCLUDE_DIRS} ${OMPL_INCLUDE_DIRS})
target_link_libraries(utm_core PUBLIC Eigen3::Eigen ${OCTOMAP_LIBRARIES} ${OMPL_LIBRARIES} fmt::fmt
                      Threads::Threads)
