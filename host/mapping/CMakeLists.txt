# Mapping for the service robot (thesis ch. 6): the navigation graph taught by following a
# person, its doors and rooms, routes on it, the zoom-location cover of the active object
# search, triangulation of objects and the map file; odometry, the occupancy grid, scan matching,
# SLAM and localization from the laser, following the person on the tour, and drawing the map.
add_library(apprentice_mapping STATIC
  pose2.cc navigation_graph.cc route_planner.cc zoom_cover.cc triangulation.cc home_map.cc
  map_file.cc laser_scan.cc occupancy_grid.cc scan_matcher.cc laser_slam.cc person_following.cc
  map_plot.cc)
target_include_directories(apprentice_mapping PUBLIC ${APPRENTICE_ROOT})
target_link_libraries(apprentice_mapping PUBLIC apprentice_common
  apprentice_proto_host Eigen3::Eigen opencv_core opencv_imgproc)
apprentice_warnings(apprentice_mapping)
