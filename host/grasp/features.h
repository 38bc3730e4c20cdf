// Features of a glove recording for the two recognizers of thesis 4.3.
//  - Fingertip features (4.1.1.2): p = M (x - x_r), eq. 4.1, for the thumb, index and little
//    fingertip sensors relative to the back-of-hand sensor, in the hand frame (M of eq. 4.2).
//  - ArmState (4.3.5): the back-of-hand sensor's position and Euler angles relative to the
//    final hand pose (4.3.5.1), plus their velocities: 12 parameters per time step.
//  - The trajectory distance of 4.3.5.2: DFT components 1..f_c of each normalized, resampled
//    parameter (eqs. 4.5 to 4.9).
#pragma once
#include <complex>
#include <vector>

#include <Eigen/Dense>

#include "proto/grasp.pb.h"

namespace apprentice::grasp {

/// Dimension of a fingertip posture: three fingertips, three coordinates (m).
constexpr int kPostureDim = 9;
/// Parameters of an ArmState: x, y, z (m), azimuth, elevation, roll (rad), and their rates.
constexpr int kArmStateDim = 12;

/// M of eq. 4.2 from the Euler angles azimuth phi, elevation psi and roll gamma (rad): the
/// rotation from the transmitter frame into the hand frame, M = (Rz(phi) Ry(psi) Rx(gamma))^T.
Eigen::Matrix3d handRotationFromEuler(double azimuth_rad, double elevation_rad, double roll_rad);

/// Euler angles (azimuth, elevation, roll) of a sensor orientation R (sensor to transmitter),
/// R = Rz Ry Rx; the inverse of handRotationFromEuler's transpose.
Eigen::Vector3d eulerAngles(const Eigen::Matrix3d& r);

/// Orientation (sensor to transmitter) of a recorded sensor, from its quaternion.
Eigen::Matrix3d sensorRotation(const link::Pose& s);

/// Eq. 4.1 for one frame: thumb, index, little fingertip positions (m) in the hand frame.
Eigen::Matrix<double, kPostureDim, 1> fingertipFeatures(const link::GloveSample& frame);

/// fingertipFeatures() of every frame: T x 9.
Eigen::MatrixXd fingertipFeatureSequence(const GloveRecording& rec);

/// When each frame was taken, from the frames' time stamps (time_us): the time since the first
/// frame in nominal sample periods (1 / rec.rate_hz()). Samples need not be evenly spaced (a
/// glove's clock jitters, samples get lost); the recognizers resample by this clock, never by
/// frame index. time_us is quantized to 1 us, so an interval within 1 us of a whole number of
/// periods counts as exactly that number: evenly sampled recordings get the clock 0, 1, 2, ...
/// Throws Error if the rate is not positive or the time stamps do not increase.
Eigen::VectorXd sampleClock(const GloveRecording& rec);

/// fingertipFeatureSequence() resampled by time onto evenly spaced instants at the nominal
/// rate (round(last clock) + 1 rows from the first frame's instant to the last's), so the HMMs
/// see one posture per sample period however the samples arrived.
Eigen::MatrixXd evenFingertipFeatureSequence(const GloveRecording& rec);

/// The ArmState trajectory, T x 12: back-of-hand position (m) and Euler angles (rad, unwrapped
/// along time) relative to the last frame's hand pose, then their time derivatives (m/s, rad/s)
/// by central differences over the frames' time stamps (sampleClock()).
Eigen::MatrixXd armStateTrajectory(const GloveRecording& rec);

/// Each column resampled to k points evenly spaced over the rows (linear interpolation), as
/// if the rows were evenly spaced in time. Throws Error if k < 2 or the trajectory has no rows.
Eigen::MatrixXd resample(const Eigen::MatrixXd& trajectory, int k);

/// Each column resampled at k instants evenly spaced in time from times(0) to times(T - 1),
/// row t having been taken at times(t) (any unit, strictly increasing), by linear
/// interpolation between the rows around each instant. Throws Error if k < 2, the trajectory
/// has no rows, times has another length or does not increase.
Eigen::MatrixXd resample(const Eigen::MatrixXd& trajectory, const Eigen::VectorXd& times, int k);

/// Eq. 4.5: X(mu) = 1/N sum_n x(n) exp(-j mu n 2 pi / N) for mu = 1 .. f_c.
std::vector<std::complex<double>> dftComponents(const Eigen::VectorXd& x, int cutoff_fc);

/// Eq. 4.6: sum over mu = 1..f_c of |X(mu) - Y(mu)|^2, for equally long x and y.
double dftDistance(const Eigen::VectorXd& x, const Eigen::VectorXd& y, int cutoff_fc);

/// Eq. 4.4, the naive distance, for comparison.
double euclideanDistance(const Eigen::VectorXd& x, const Eigen::VectorXd& y);

}  // namespace apprentice::grasp
