# Robot vision (thesis ch. 3, 6.3): descriptors, quantization, cooccurrence histograms,
# detection, SIFT verification and pose, rotation estimation, tracking, object learning; camera
# calibration (intrinsics, pose on the table, hand-eye) and its file; learned table objects and
# their poses on the table from a calibrated camera (5.3.1, 6.3.1).
add_library(apprentice_vision STATIC
  descriptors.cc cluster_scheme.cc cooccurrence_histogram.cc object_model.cc detector.cc
  sift_verifier.cc image_io.cc detection_benchmark.cc object_learning.cc rotation_estimator.cc
  alpha_beta_filter.cc camera.cc vision_bench.cc chessboard.cc camera_calibration.cc
  hand_eye_calibration.cc table_object.cc table_perception.cc)
target_include_directories(apprentice_vision PUBLIC ${APPRENTICE_ROOT})
target_link_libraries(apprentice_vision PUBLIC apprentice_common apprentice_proto_host
  opencv_core opencv_imgproc opencv_imgcodecs opencv_features2d opencv_calib3d opencv_videoio
  Eigen3::Eigen)
target_compile_options(apprentice_vision PRIVATE -O3)
# The nearest-centre kernels of every vector width must round alike (no contracted
# multiply-adds), so quantization does not depend on the CPU.
set_source_files_properties(cluster_scheme.cc PROPERTIES COMPILE_OPTIONS -ffp-contract=off)
apprentice_warnings(apprentice_vision)
