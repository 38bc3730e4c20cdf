#include "host/grasp/recording.h"

#include <algorithm>
#include <cmath>
#include <filesystem>

#include "common/error.h"
#include "common/files.h"
#include "host/grasp/features.h"
#include "host/grasp/grasp_type.h"

namespace apprentice::grasp {

namespace fs = std::filesystem;

void validateRecording(const GloveRecording& rec, const std::string& where, bool require_label,
                       int min_frames) {
  if (rec.frames_size() == 0) throw Error(where + ": recording has no frames");
  if (rec.frames_size() < min_frames)
    throw Error(where + ": recording has " + std::to_string(rec.frames_size()) +
                " frames, too short (at least " + std::to_string(min_frames) + ")");
  if (!(rec.rate_hz() > 0) || !std::isfinite(rec.rate_hz()))
    throw Error(where + ": rate_hz is " + std::to_string(rec.rate_hz()) + ", must be > 0");
  if (rec.grasp().empty()) {
    if (require_label) throw Error(where + ": recording has no grasp label");
  } else {
    graspTypeIndex(rec.grasp(), where);
  }
  for (int f = 0; f < rec.frames_size(); ++f) {
    const link::GloveSample& fr = rec.frames(f);
    const std::string at = where + ": frame " + std::to_string(f);
    if (fr.sensors_size() != kGloveSensors)
      throw Error(at + " has " + std::to_string(fr.sensors_size()) + " sensors, expected " +
                  std::to_string(kGloveSensors) + " (back of hand, thumb, index, little)");
    if (f > 0 && fr.time_us() <= rec.frames(f - 1).time_us())
      throw Error(at + ": time_us " + std::to_string(fr.time_us()) + " does not increase");
    for (int s = 0; s < fr.sensors_size(); ++s) {
      const link::Pose& p = fr.sensors(s);
      const double v[7] = {p.x_m(), p.y_m(), p.z_m(), p.qw(), p.qx(), p.qy(), p.qz()};
      for (double x : v)
        if (!std::isfinite(x))
          throw Error(at + " sensor " + std::to_string(s) + " has a NaN or infinite value");
      const double qn = std::sqrt(v[3] * v[3] + v[4] * v[4] + v[5] * v[5] + v[6] * v[6]);
      if (std::abs(qn - 1.0) > 0.05)
        throw Error(at + " sensor " + std::to_string(s) + " quaternion has norm " +
                    std::to_string(qn) + ", not a unit quaternion");
    }
  }
}

GloveRecording readRecording(const std::string& path, bool require_label) {
  std::error_code ec;
  if (fs::is_directory(path, ec)) throw Error(path + ": is a directory, not a glove recording");
  GloveRecording rec;
  readProtoFile(path, rec);
  validateRecording(rec, path, require_label);
  return rec;
}

std::vector<GloveRecording> readRecordingFolder(const std::string& dir) {
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) throw Error(dir + ": not a directory of glove recordings");
  std::vector<fs::path> files;
  for (auto it = fs::recursive_directory_iterator(dir, ec); !ec && it != fs::end(it);
       it.increment(ec))
    if (it->is_regular_file() && it->path().extension() == ".pb") files.push_back(it->path());
  if (ec) throw Error(dir + ": " + ec.message());
  std::sort(files.begin(), files.end());
  if (files.empty()) throw Error(dir + ": no .pb glove recordings found");
  std::vector<GloveRecording> out;
  for (const auto& f : files) {
    GloveRecording rec = readRecording(f.string(), /*require_label=*/false);
    const std::string folder = f.parent_path().filename().string();
    const bool folder_is_grasp =
        std::find(graspTypeNames().begin(), graspTypeNames().end(), folder) !=
        graspTypeNames().end();
    if (rec.grasp().empty()) {
      if (!folder_is_grasp)
        throw Error(f.string() + ": recording has no grasp label and its folder '" + folder +
                    "' is not a grasp type");
      rec.set_grasp(folder);
    } else if (folder_is_grasp && folder != rec.grasp()) {
      throw Error(f.string() + ": labelled '" + rec.grasp() + "' but stored under '" + folder +
                  "'");
    }
    out.push_back(std::move(rec));
  }
  return out;
}

GloveRecording firstFraction(const GloveRecording& rec, double fraction) {
  if (!(fraction > 0 && fraction <= 1))
    throw Error("grasp fraction " + std::to_string(fraction) + " is outside (0, 1]");
  // By time, not by frame count: the frames taken in the first `fraction` of the grasp's
  // duration, the duration counting the last sample's period (so an evenly sampled grasp of
  // n frames keeps ceil(fraction n) of them).
  const int n = rec.frames_size();
  const Eigen::VectorXd clock = sampleClock(rec);
  const double until = fraction * (clock(n - 1) + 1) - 1e-9;
  int taken = 0;
  while (taken < n && clock(taken) < until) ++taken;
  const int keep = std::min(n, std::max(kMinPartialFrames, taken));
  GloveRecording out = rec;
  out.mutable_frames()->DeleteSubrange(keep, n - keep);
  return out;
}

}  // namespace apprentice::grasp
