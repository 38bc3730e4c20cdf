# Generic learning: HMMs (scaled forward-backward over per-step observation likelihoods,
# discrete Baum-Welch, continuous-observation HMMs) and K-means vector quantization.
add_library(apprentice_learning STATIC hmm.cc hmm_continuous.cc codebook.cc)
target_include_directories(apprentice_learning PUBLIC ${APPRENTICE_ROOT})
target_link_libraries(apprentice_learning PUBLIC Eigen3::Eigen opencv_core apprentice_common)
apprentice_warnings(apprentice_learning)
