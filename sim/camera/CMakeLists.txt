# Simulated camera: pinhole renderer of textured tabletop objects and the CODID-like detection
# benchmark generator. OpenCV and Eigen only; nothing of the host is included or linked.
add_library(apprentice_sim_camera STATIC pinhole_renderer.cc codid_benchmark.cc simulated_camera.cc)
target_include_directories(apprentice_sim_camera PUBLIC ${APPRENTICE_ROOT})
target_link_libraries(apprentice_sim_camera PUBLIC opencv_core opencv_imgproc opencv_imgcodecs opencv_calib3d Eigen3::Eigen)
target_compile_options(apprentice_sim_camera PRIVATE -O3)
apprentice_warnings(apprentice_sim_camera)
