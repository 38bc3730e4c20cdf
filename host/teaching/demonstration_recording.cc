#include "host/teaching/demonstration_recording.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <thread>

#include <opencv2/imgcodecs.hpp>
#include <unistd.h>

#include "common/error.h"
#include "common/files.h"
#include "host/grasp/recording.h"
#include "host/link/glove_stream.h"
#include "host/robot/sim_camera.h"

namespace apprentice::teaching {

namespace {

sim::SimRequest demonstrationRequest(const std::vector<sim::DemonstrationMove>& moves, const RecordOptions& o,
                                     bool check_only) {
  sim::SimRequest req;
  sim::Demonstration* d = req.mutable_start_demonstration();
  for (const auto& m : moves) *d->add_moves() = m;
  d->set_seed(o.seed);
  d->set_speed(o.person_speed);
  if (o.white_glove_noise_m) d->set_white_glove_noise_m(*o.white_glove_noise_m);
  d->set_check_only(check_only);
  return req;
}

double wrapDeg(double d) {
  d = std::fmod(d, 360.0);
  if (d > 180) d -= 360;
  if (d <= -180) d += 360;
  return d;
}

Eigen::Vector3d handAt(const link::GloveSample& s) {
  const link::Pose& p = s.sensors(0);
  return {p.x_m(), p.y_m(), p.z_m()};
}

// The glove sample nearest to t (samples in time order).
const link::GloveSample& sampleNear(const grasp::GloveRecording& g, uint64_t t_us) {
  const auto& f = g.frames();
  auto it = std::lower_bound(f.begin(), f.end(), t_us,
                             [](const link::GloveSample& s, uint64_t t) { return s.time_us() < t; });
  if (it == f.end()) return f[f.size() - 1];
  if (it != f.begin() && t_us - std::prev(it)->time_us() < it->time_us() - t_us) return *std::prev(it);
  return *it;
}

std::string seconds(double s) {
  char b[32];
  std::snprintf(b, sizeof(b), "%.2f s", s);
  return b;
}

}  // namespace

void checkDemonstration(link::SimClient& sim, const std::vector<sim::DemonstrationMove>& moves,
                        const RecordOptions& o) {
  try {
    sim.request(demonstrationRequest(moves, o, true));
  } catch (const Error& e) {
    throw Error(std::string("the person cannot perform this script: ") + e.what());
  }
}

RecordedDemonstration recordDemonstration(link::LinkClient& link, link::SimClient& sim,
                                          const vision::CalibratedCamera& calibration,
                                          const std::vector<vision::TableObject>& models,
                                          const grasp::GraspRecognizer& recognizer,
                                          const std::vector<sim::DemonstrationMove>& moves,
                                          const RecordOptions& o) {
  if (!(o.frame_interval_s > 0) || !(o.timeout_s > 0) || o.frames_per_release < 1)
    throw Error("recording: frame interval and timeout must be > 0, frames per release >= 1");
  checkDemonstration(sim, moves, o);
  RecordedDemonstration rec;
  rec.glove.set_rate_hz(30.0);
  rec.glove.set_user("demonstration (seed " + std::to_string(o.seed) + ")");
  std::vector<link::GloveSample> samples;
  {
    link::GloveStream glove(link, 10);
    // The board grabs the scene camera's frames at fixed instants of firmware time (the first
    // at its next tick, so before the person begins); the host takes them as they come.
    sim::SimRequest stream_req;
    stream_req.mutable_stream_frames()->set_camera("scene");
    stream_req.mutable_stream_frames()->set_interval_s(o.frame_interval_s);
    stream_req.mutable_stream_frames()->set_max_queued(256);  // the most a board keeps
    sim.request(stream_req);
    // However the recording ends, the board stops grabbing (frames it still holds are left).
    struct StopStream {
      link::SimClient& sim;
      ~StopStream() {
        sim::SimRequest stop;
        stop.mutable_stream_frames()->set_interval_s(0);
        try {
          sim.request(stop);
        } catch (const std::exception&) {  // the simulator is gone: nothing grabs any more
        }
      }
    } stop_stream{sim};
    sim::SimRequest take_req;
    take_req.set_take_frames(0);
    auto take = [&] {
      for (;;) {
        const sim::SimResponse r = sim.request(take_req, 30.0);
        for (const sim::CameraFrame& f : r.frames()) rec.frames.push_back(SeenFrame{f.time_us(), robot::imageFromFrame(f)});
        rec.frames_dropped = r.frame_stream().dropped();
        if (r.frame_stream().queued() == 0) return;
      }
    };
    const sim::SimResponse started = sim.request(demonstrationRequest(moves, o, false));
    rec.start_us = started.demonstration().start_us();
    // Whether the person is done (and since when), as a person says "that's it": the only
    // part of the person's account the robot reads; grasps and releases come from the glove.
    sim::SimRequest status_req;
    status_req.set_get_demonstration(true);
    for (;;) {
      take();
      const sim::SimResponse r = sim.request(status_req);
      const sim::DemonstrationStatus& st = r.demonstration();
      if (st.stopped()) throw Error("the demonstration was stopped before it was done (a scene load, an operator?)");
      if (st.done()) {
        rec.end_us = st.end_us();
        break;
      }
      if ((r.time_us() - rec.start_us) * 1e-6 > o.timeout_s)
        throw Error("the demonstration took longer than " + seconds(o.timeout_s) + " of firmware time");
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    // The table as the person left it: the stream's first frame after the end.
    const auto frames_deadline = std::chrono::steady_clock::now() + std::chrono::seconds(30);
    while (rec.frames.empty() || rec.frames.back().time_us < rec.end_us) {
      if (std::chrono::steady_clock::now() > frames_deadline)
        throw Error("the camera's frame stream stopped before the end of the demonstration");
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
      take();
    }
    // Later frames that came in the same answer: the recording ends with the first after the end.
    while (rec.frames.size() >= 2 && rec.frames[rec.frames.size() - 2].time_us >= rec.end_us) rec.frames.pop_back();
    // The glove stream lags the simulator a little: wait for the samples up to the end.
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(10);
    for (;;) {
      for (auto& s : glove.take()) samples.push_back(std::move(s));
      if (!samples.empty() && samples.back().time_us() >= rec.end_us) break;
      if (std::chrono::steady_clock::now() > deadline)
        throw Error("the glove stream stopped before the end of the demonstration");
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
  }
  for (auto& s : samples)
    if (s.time_us() >= rec.start_us && s.time_us() <= rec.end_us) *rec.glove.add_frames() = std::move(s);
  grasp::validateRecording(rec.glove, "the demonstration's glove stream");
  observeDemonstration(rec, calibration, models, recognizer, o);
  return rec;
}

void observeDemonstration(RecordedDemonstration& rec, const vision::CalibratedCamera& calibration,
                          const std::vector<vision::TableObject>& models,
                          const grasp::GraspRecognizer& recognizer, const RecordOptions& o) {
  if (rec.frames.empty()) throw Error("recording: no frames");
  if (rec.glove.frames_size() == 0) throw Error("recording: no glove samples");
  rec.handlings.clear();
  rec.warnings.clear();
  if (rec.frames_dropped > 0)
    rec.warnings.push_back(std::to_string(rec.frames_dropped) +
                           " camera frames were dropped: the host did not take them as fast as the board grabbed them");
  auto perceive = [&](int i) { return vision::perceiveTableObjects(calibration, rec.frames[size_t(i)].image, models); };
  rec.initial = perceive(0);
  std::map<std::string, vision::PerceivedObject> state;
  for (const auto& p : rec.initial) state[p.name] = p;
  const uint64_t t0 = rec.glove.frames(0).time_us();
  auto at = [&](uint64_t t) { return seconds((double(t) - double(t0)) * 1e-6); };

  const std::vector<grasp::Handling> handlings = grasp::segmentHandlings(rec.glove, o.handling);
  for (size_t k = 0; k < handlings.size(); ++k) {
    const grasp::Handling& h = handlings[k];
    ObservedHandlingResult r;
    r.handling = h;
    const std::string what = "handling " + std::to_string(k + 1) + " (closed at " + at(h.close_us) + ")";
    try {
      const grasp::GloveRecording g = grasp::graspOf(rec.glove, h);
      r.grasp = recognizer.grasps()[size_t(recognizer.classify(g))];
    } catch (const Error& e) {
      rec.warnings.push_back(what + ": grasp not recognized: " + e.what());
    }
    // After the release, until the hand closes on the next object: the frames in which the
    // hand is farthest from where it let go, so that it hides the least (while the person
    // retreats and rests; the reach for the next object is in the window too, so that a
    // frame is found even when few were grabbed).
    const uint64_t from = h.open_us;
    const uint64_t until = k + 1 < handlings.size() ? handlings[k + 1].close_us : UINT64_MAX;
    const Eigen::Vector3d released = handAt(rec.glove.frames(int(h.open_index)));
    std::vector<std::pair<double, int>> candidates;
    for (size_t i = 1; i < rec.frames.size(); ++i) {
      const uint64_t t = rec.frames[i].time_us;
      if (t < from || t > until) continue;
      candidates.push_back({-(handAt(sampleNear(rec.glove, t)) - released).norm(), int(i)});
    }
    std::sort(candidates.begin(), candidates.end());
    if (candidates.empty()) {
      rec.warnings.push_back(what + ": no camera frame after the release");
      rec.handlings.push_back(r);
      continue;
    }
    std::vector<vision::PerceivedObject> seen;
    int seen_frame = -1;
    size_t best_count = 0;
    for (size_t c = 0; c < candidates.size() && c < size_t(o.frames_per_release); ++c) {
      std::vector<vision::PerceivedObject> s = perceive(candidates[c].second);
      size_t known = 0;
      for (const auto& p : s) known += state.count(p.name);
      if (seen_frame < 0 || known > best_count) {
        seen = std::move(s);
        seen_frame = candidates[c].second;
        best_count = known;
      }
      if (best_count >= state.size()) break;
    }
    r.frame = seen_frame;
    // The moved object: the largest change against what was seen before, in units of the
    // thresholds; an object seen for the first time counts only when nothing else moved.
    double best = 0;
    const vision::PerceivedObject* moved = nullptr;
    const vision::PerceivedObject* appeared = nullptr;
    for (const auto& p : seen) {
      const auto it = state.find(p.name);
      if (it == state.end()) {
        appeared = &p;
        continue;
      }
      const double d = std::hypot(p.x_m - it->second.x_m, p.y_m - it->second.y_m);
      const double turn = p.theta_defined && it->second.theta_defined ? std::abs(wrapDeg(p.theta_deg - it->second.theta_deg)) : 0;
      const double score = std::max(d / o.min_move_m, turn / o.min_turn_deg);
      if (score > best) {
        best = score;
        moved = &p;
        r.moved_m = d;
        r.turned_deg = turn;
      }
    }
    if (best >= 1.0 && moved) {
      r.moved = true;
      r.object = *moved;
    } else if (appeared) {
      r.moved = true;
      r.object = *appeared;
      r.moved_m = r.turned_deg = 0;
      rec.warnings.push_back(what + ": '" + appeared->name + "' was not seen before; taken as the moved object");
    } else {
      rec.warnings.push_back(what + ": no object the robot knows moved (largest change " +
                             std::to_string(best * o.min_move_m * 1000).substr(0, 5) + " mm equivalent)");
    }
    if (r.moved) state[r.object.name] = r.object;
    for (const auto& [name, p] : state) {
      bool found = false;
      for (const auto& s : seen) found = found || s.name == name;
      if (!found) rec.warnings.push_back(what + ": '" + name + "' not seen after the release");
    }
    rec.handlings.push_back(r);
  }
  if (handlings.empty()) rec.warnings.push_back("the glove never closed on anything: no handling found");
}

task::Demonstration observations(const RecordedDemonstration& rec) {
  task::Demonstration d;
  for (const auto& p : rec.initial) {
    task::Move* m = d.add_initial();
    m->set_object(p.name);
    m->set_x(p.x_m);
    m->set_y(p.y_m);
    m->set_theta_deg(p.theta_deg);
  }
  for (const auto& h : rec.handlings) {
    if (!h.moved) continue;
    task::Move* m = d.add_moves();
    m->set_object(h.object.name);
    m->set_x(h.object.x_m);
    m->set_y(h.object.y_m);
    m->set_theta_deg(h.object.theta_deg);
    m->set_grasp(h.grasp);
  }
  return d;
}

namespace {
std::string frameName(int i, const char* ext) {
  char b[32];
  std::snprintf(b, sizeof(b), "%04d.%s", i, ext);
  return b;
}
}  // namespace

RecordingReport recordingReport(const RecordedDemonstration& rec, const std::string& dir) {
  RecordingReport r;
  r.set_out(dir);
  r.set_glove_samples(uint32_t(rec.glove.frames_size()));
  r.set_frames_grabbed(uint32_t(rec.frames.size()));
  r.set_frames_dropped(rec.frames_dropped);
  r.set_duration_s(double(rec.end_us - rec.start_us) * 1e-6);
  const task::Demonstration d = observations(rec);
  *r.mutable_initial() = d.initial();
  r.set_initial_frame(frameName(0, "png"));
  const double t0 = rec.glove.frames_size() ? double(rec.glove.frames(0).time_us()) : double(rec.start_us);
  for (const auto& h : rec.handlings) {
    ObservedHandling* o = r.add_handlings();
    o->set_grasp_closed_s((double(h.handling.close_us) - t0) * 1e-6);
    o->set_released_s((double(h.handling.open_us) - t0) * 1e-6);
    o->set_grasp(h.grasp);
    if (h.moved) {
      o->set_object(h.object.name);
      o->set_x(h.object.x_m);
      o->set_y(h.object.y_m);
      o->set_theta_deg(h.object.theta_deg);
      o->set_moved_m(h.moved_m);
      o->set_turned_deg(h.turned_deg);
    }
    if (h.frame >= 0) {
      o->set_frame(frameName(h.frame, "png"));
      o->set_frame_s((double(rec.frames[size_t(h.frame)].time_us) - t0) * 1e-6);
    }
  }
  for (const auto& w : rec.warnings) r.add_warnings(w);
  r.set_ground_truth_refused(true);
  return r;
}

void writeRecording(const std::string& dir, const RecordedDemonstration& rec) {
  namespace fs = std::filesystem;
  if (dir.empty()) throw Error("recording: no output folder");
  if (fs::exists(dir)) throw Error(dir + " exists: give a new folder for the recording");
  const fs::path final_dir(dir);
  const fs::path tmp = final_dir.string() + ".partial-" + std::to_string(::getpid());
  fs::remove_all(tmp);
  try {
    fs::create_directories(tmp / "frames");
    std::vector<bool> looked(rec.frames.size(), false);
    if (!looked.empty()) looked[0] = true;
    for (const auto& h : rec.handlings)
      if (h.frame >= 0) looked[size_t(h.frame)] = true;
    for (size_t i = 0; i < rec.frames.size(); ++i) {
      const fs::path f = tmp / "frames";
      if (!cv::imwrite((f / frameName(int(i), "jpg")).string(), rec.frames[i].image, {cv::IMWRITE_JPEG_QUALITY, 85}) ||
          (looked[i] && !cv::imwrite((f / frameName(int(i), "png")).string(), rec.frames[i].image)))
        throw Error("cannot write frame " + std::to_string(i) + " into " + f.string());
    }
    writeProtoFile((tmp / "glove.pb").string(), rec.glove);
    task::DemonstrationSet set;
    *set.add_demonstrations() = observations(rec);
    writeJsonFile((tmp / "observations.json").string(), set);
    writeJsonFile((tmp / "recording.json").string(), recordingReport(rec, dir));
    fs::rename(tmp, final_dir);
  } catch (...) {
    std::error_code ec;
    fs::remove_all(tmp, ec);
    throw;
  }
}

}  // namespace apprentice::teaching
