#include "host/fixture_robot/run_figures.h"

#include <algorithm>
#include <map>

#include "common/error.h"
#include "common/files.h"
#include "host/common/report_values.h"
#include "host/fixture/synthetic_operator.h"
#include "host/fixture/virtual_fixture.h"

namespace apprentice::fixture_robot {

std::vector<Eigen::Vector3d> toPoints(const google::protobuf::RepeatedPtrField<RunPoint>& ps) {
  std::vector<Eigen::Vector3d> out;
  out.reserve(ps.size());
  for (const auto& p : ps) out.push_back(toPoint(p));
  return out;
}

Eigen::Vector3d toPoint(const RunPoint& p) { return {p.x_m(), p.y_m(), p.z_m()}; }

RunPoint toRunPoint(const Eigen::Vector3d& p) {
  RunPoint r;
  r.set_x_m(p.x());
  r.set_y_m(p.y());
  r.set_z_m(p.z());
  return r;
}

std::vector<Eigen::Vector3d> stateDirections(const FixtureModel& m) {
  std::vector<Eigen::Vector3d> d;
  for (const auto& s : m.states()) d.emplace_back(s.direction(0), s.direction(1), s.direction(2));
  return d;
}

namespace {

void checkPath(const google::protobuf::RepeatedPtrField<RunPoint>& ps, const std::string& where,
               const std::string& field) {
  if (ps.size() < 2)
    throw Error(where + ": " + field + " has " + std::to_string(ps.size()) + " point(s), needs at least 2");
  for (int i = 0; i < ps.size(); ++i)
    if (!toPoint(ps[i]).allFinite()) throw Error(where + ": " + field + " point " + std::to_string(i) + " is not finite");
}

}  // namespace

void validateFixtureRun(const FixtureRun& run, const std::string& where) {
  if (run.format_version() != kFixtureRunFormatVersion)
    throw Error(where + ": format_version " + std::to_string(run.format_version()) + ", expected " +
                std::to_string(kFixtureRunFormatVersion) + " (not a fixture run recording?)");
  checkPath(run.waypoints_m(), where, "waypoints_m");
  checkPath(run.followed_m(), where, "followed_m");
  if (run.samples_size() < 2)
    throw Error(where + ": " + std::to_string(run.samples_size()) + " samples; a run needs at least 2");
  double last = -INFINITY;
  for (int i = 0; i < run.samples_size(); ++i) {
    const auto& s = run.samples(i);
    const std::string at = where + ": sample " + std::to_string(i);
    if (!std::isfinite(s.time_s())) throw Error(at + ": time_s is not finite");
    if (s.time_s() < last) throw Error(at + ": time_s goes backwards");
    last = s.time_s();
    if (!toPoint(s.tool_m()).allFinite()) throw Error(at + ": tool_m is not finite");
    if (!(s.k() >= 0 && s.k() <= 1)) throw Error(at + ": k " + std::to_string(s.k()) + " is not in [0, 1]");
    if (s.state() < -1) throw Error(at + ": state " + std::to_string(s.state()) + " is below -1");
    for (float p : s.state_probability())
      if (!(p >= 0 && p <= 1.0001f)) throw Error(at + ": a state_probability is not in [0, 1]");
  }
  last = -INFINITY;
  for (int i = 0; i < run.hand_size(); ++i) {
    const auto& h = run.hand(i);
    const std::string at = where + ": hand sample " + std::to_string(i);
    if (!std::isfinite(h.time_s()) || !toPoint(h.hand_m()).allFinite()) throw Error(at + " is not finite");
    if (h.time_s() < last) throw Error(at + ": time_s goes backwards");
    last = h.time_s();
  }
  if (run.segment_start_s_size() > run.followed_m_size() - 1)
    throw Error(where + ": " + std::to_string(run.segment_start_s_size()) + " segment start times for " +
                std::to_string(run.followed_m_size() - 1) + " followed segments");
  for (int i = 0; i < run.segment_start_s_size(); ++i)
    if (!std::isfinite(run.segment_start_s(i)))
      throw Error(where + ": segment_start_s " + std::to_string(i) + " is not finite");
  if (!std::isfinite(run.duration_s()) || run.duration_s() < 0)
    throw Error(where + ": duration_s must be finite and >= 0");
}

FixtureRun loadFixtureRun(const std::string& path) {
  FixtureRun run;
  readProtoFile(path, run);
  validateFixtureRun(run, path);
  return run;
}

void saveFixtureRun(const std::string& path, const FixtureRun& run) {
  validateFixtureRun(run, path);
  writeProtoFile(path, run);
}

Demonstration runDemonstration(const FixtureRun& run) {
  Demonstration d;
  d.samples.reserve(run.samples_size());
  for (const auto& s : run.samples()) d.samples.push_back({toPoint(s.tool_m()), s.time_s()});
  return d;
}

bool segmentOnPath(const std::vector<Eigen::Vector3d>& intended, const Eigen::Vector3d& a,
                   const Eigen::Vector3d& b, double tol) {
  return fixture::distanceToPath_m(intended, a) <= tol && fixture::distanceToPath_m(intended, b) <= tol &&
         fixture::distanceToPath_m(intended, 0.5 * (a + b)) <= tol;
}

RunFigures computeRunFigures(const FixtureRun& run, const std::vector<Eigen::Vector3d>* directions) {
  RunFigures f;
  const auto intended = toPoints(run.waypoints_m());
  const auto followed = toPoints(run.followed_m());
  f.duration_s = run.duration_s();
  f.completed = run.completed() && !run.timed_out();

  std::vector<int> used;  // samples inside the operator's run
  for (int i = 0; i < run.samples_size(); ++i) {
    const double t = run.samples(i).time_s();
    if (t >= 0 && t <= run.duration_s() + 1e-9) used.push_back(i);
  }
  f.samples = static_cast<int>(used.size());
  if (used.empty()) throw Error("run has no samples between the operator's start and done");
  double sum_i = 0, sum_f = 0, sum_k = 0;
  for (int i : used) {
    const Eigen::Vector3d p = toPoint(run.samples(i).tool_m());
    const double di = fixture::distanceToPath_m(intended, p);
    const double df = fixture::distanceToPath_m(followed, p);
    sum_i += di * di;
    sum_f += df * df;
    sum_k += run.samples(i).k();
    f.max_deviation_m = std::max(f.max_deviation_m, di);
  }
  f.rms_deviation_m = std::sqrt(sum_i / used.size());
  f.rms_from_followed_m = std::sqrt(sum_f / used.size());
  f.mean_k = sum_k / used.size();

  const int segments = static_cast<int>(followed.size()) - 1;
  for (int s = 0; s < segments; ++s) {
    if (!segmentOnPath(intended, followed[s], followed[s + 1])) {
      f.leave_segment = s;
      break;
    }
  }
  f.has_detour = f.leave_segment >= 0;
  // Whether a most probable state's line points along d (within 30 deg); without the
  // model's directions every state counts as along.
  auto holdsAlong = [&](int state, const Eigen::Vector3d& d) {
    if (!directions || directions->empty()) return true;
    return state >= 0 && state < static_cast<int>(directions->size()) &&
           (*directions)[state].dot(d) >= std::cos(30.0 * M_PI / 180.0);
  };
  auto segStart = [&](int s) { return s >= 0 && s < run.segment_start_s_size() ? run.segment_start_s(s) : NAN; };
  if (f.has_detour) {
    for (int s = f.leave_segment + 1; s < segments; ++s) {
      if (segmentOnPath(intended, followed[s], followed[s + 1])) {
        f.return_segment = s;
        break;
      }
    }
    f.leave_time_s = segStart(f.leave_segment);
    f.return_time_s = segStart(f.return_segment);
    if (run.fixture() && std::isfinite(f.leave_time_s)) {
      for (int i : used) {
        const auto& s = run.samples(i);
        if (s.time_s() >= f.leave_time_s && s.k() <= kReleasedK) {
          f.k_drop_s = s.time_s() - f.leave_time_s;
          break;
        }
      }
    }
    // Letting go of the line left: k falls, or the HMM moves to another line's state (for a
    // lift over a box, the trained +z state, whose fixture then holds the lift's direction).
    if (run.fixture() && std::isfinite(f.leave_time_s) && f.leave_segment >= 1) {
      const Eigen::Vector3d left_dir = (followed[f.leave_segment] - followed[f.leave_segment - 1]).normalized();
      for (int i : used) {
        const auto& s = run.samples(i);
        if (s.time_s() >= f.leave_time_s && (s.k() <= kReleasedK || !holdsAlong(s.state(), left_dir))) {
          f.release_s = s.time_s() - f.leave_time_s;
          break;
        }
      }
    }
    // The fixture holds again when k >= 0.7 with the state of the line the operator is back
    // on (not, say, the descent's state on the way back down).
    const Eigen::Vector3d return_dir =
        f.return_segment >= 0 ? (followed[f.return_segment + 1] - followed[f.return_segment]).normalized()
                              : Eigen::Vector3d::Zero();
    if (run.fixture() && std::isfinite(f.return_time_s)) {
      for (int i : used) {
        const auto& s = run.samples(i);
        if (s.time_s() >= f.return_time_s && s.k() >= kHoldingK && holdsAlong(s.state(), return_dir)) {
          f.regained = true;
          f.regain_s = s.time_s() - f.return_time_s;
          break;
        }
      }
    }
    // The detour is done when the operator completed the path and the EE really went round:
    // between leaving and returning it got as far from the intended path as the detour's
    // farthest corner, less kDetourReach_m (a fixture that held the EE on the line fails).
    const int last_corner = f.return_segment >= 0 ? f.return_segment : segments;
    double detour_offset = 0;
    for (int c = f.leave_segment + 1; c <= last_corner; ++c)
      detour_offset = std::max(detour_offset, fixture::distanceToPath_m(intended, followed[c]));
    const double t_leave = std::isfinite(f.leave_time_s) ? f.leave_time_s : 0.0;
    const double t_back = std::isfinite(f.return_time_s) ? f.return_time_s : run.duration_s();
    double reached = 0;
    for (int i : used) {
      const auto& s = run.samples(i);
      if (s.time_s() < t_leave || s.time_s() > t_back) continue;
      reached = std::max(reached, fixture::distanceToPath_m(intended, toPoint(s.tool_m())));
    }
    f.detour_reach_m = reached;
    f.detour_completed = f.completed && reached >= detour_offset - kDetourReach_m;
  }

  if (directions && !directions->empty() && !f.has_detour && run.segment_start_s_size() == segments) {
    const double cos30 = std::cos(30.0 * M_PI / 180.0);
    auto along = [&](int state, const Eigen::Vector3d& d) {
      return state >= 0 && state < static_cast<int>(directions->size()) && (*directions)[state].dot(d) >= cos30;
    };
    f.right_states = true;
    for (int s = 0; s < segments; ++s) {
      const Eigen::Vector3d d = (followed[s + 1] - followed[s]).normalized();
      const double t0 = run.segment_start_s(s);
      const double t1 = s + 1 < segments ? run.segment_start_s(s + 1) : run.duration_s();
      int n = 0, good = 0;
      std::map<int, int> votes;
      for (int i : used) {
        const auto& smp = run.samples(i);
        if (smp.time_s() < t0 || smp.time_s() >= t1) continue;
        ++n;
        if (along(smp.state(), d)) ++good;
        if (smp.state() >= 0) ++votes[smp.state()];
      }
      f.state_agreement.push_back(n ? static_cast<double>(good) / n : 0.0);
      int mode = -1, best = 0;
      for (const auto& [st, c] : votes)
        if (c > best) mode = st, best = c;
      if (!along(mode, d)) f.right_states = false;
    }
  }
  return f;
}

RunFiguresReport figuresReport(const RunFigures& f, bool fixture) {
  using report::setFinite;
  RunFiguresReport r;
  r.set_rms_deviation_m(f.rms_deviation_m);
  r.set_rms_from_followed_m(f.rms_from_followed_m);
  r.set_max_deviation_m(f.max_deviation_m);
  r.set_duration_s(f.duration_s);
  r.set_completed(f.completed);
  r.set_mean_k(f.mean_k);
  r.set_has_detour(f.has_detour);
  if (f.has_detour) {
    DetourReport& d = *r.mutable_detour_figures()->mutable_detour();
    d.set_leave_segment(f.leave_segment);
    if (f.return_segment >= 0) d.mutable_return_segment()->set_value(f.return_segment);
    setFinite(d, &DetourReport::mutable_leave_time_s, f.leave_time_s);
    setFinite(d, &DetourReport::mutable_return_time_s, f.return_time_s);
    d.set_detour_completed(f.detour_completed);
    setFinite(d, &DetourReport::mutable_detour_reach_m, f.detour_reach_m);
    if (fixture) {
      setFinite(d, &DetourReport::mutable_k_drop_s, f.k_drop_s);
      d.mutable_k_drop_within_0_5_s()->set_value(std::isfinite(f.k_drop_s) && f.k_drop_s <= 0.5);
      setFinite(d, &DetourReport::mutable_release_s, f.release_s);
      d.mutable_released_within_0_5_s()->set_value(std::isfinite(f.release_s) && f.release_s <= 0.5);
      d.mutable_regained()->set_value(f.regained);
      setFinite(d, &DetourReport::mutable_regain_s, f.regain_s);
    }
  }
  if (!f.state_agreement.empty()) {
    r.mutable_agreement()->mutable_state_agreement()->Assign(f.state_agreement.begin(), f.state_agreement.end());
    r.mutable_agreement()->set_right_states(f.right_states);
  }
  return r;
}

FixtureReplay replayFixture(const FixtureRun& run, const FixtureModel& model) {
  fixture::VirtualFixture vf(model);
  FixtureReplay r;
  r.from_hand = run.hand_size() >= 2;
  const int n = vf.states();
  Eigen::VectorXd svm = Eigen::VectorXd::Zero(n);
  int h = 0;
  auto feed = [&](const Eigen::Vector3d& p, double t) {
    const auto& e = vf.observe({p, t});
    if (e.observed) svm = e.svm_probabilities;
  };
  for (const auto& s : run.samples()) {
    if (r.from_hand) {
      while (h < run.hand_size() && run.hand(h).time_s() <= s.time_s()) {
        feed(toPoint(run.hand(h).hand_m()), run.hand(h).time_s());
        ++h;
      }
    } else {
      feed(toPoint(s.tool_m()), s.time_s());
    }
    const auto& e = vf.estimate();
    r.svm.push_back(svm);
    r.hmm.push_back(e.state_probabilities.size() == n ? e.state_probabilities : Eigen::VectorXd::Zero(n));
    r.state.push_back(e.state);
    r.k.push_back(e.k);
  }
  return r;
}

}  // namespace apprentice::fixture_robot
