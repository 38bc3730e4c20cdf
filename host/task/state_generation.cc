#include "host/task/state_generation.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <set>
#include <tuple>

#include <opencv2/core.hpp>

#include "common/error.h"
#include "host/task/geometry.h"
#include "proto/task.pb.h"

namespace apprentice::task {

namespace {

ObservedMove moveFrom(const Move& m, const std::string& field) {
  if (m.object().empty()) throw Error(field + ".object is empty");
  for (auto [v, f] : {std::pair{m.x(), "x"}, {m.y(), "y"}, {m.theta_deg(), "theta_deg"}})
    if (!std::isfinite(v)) throw Error(field + "." + f + " is not a finite number");
  if (std::abs(m.x()) > 100 || std::abs(m.y()) > 100)
    throw Error(field + ": position is more than 100 m from the origin (x, y are metres)");
  return ObservedMove{m.object(), m.x(), m.y(), m.theta_deg()};
}

std::string label(int k) {
  std::string s;
  for (++k; k > 0; k = (k - 1) / 26) s.insert(s.begin(), static_cast<char>('A' + (k - 1) % 26));
  return s;
}

// One placement of an object with what could serve as its reference at that moment.
struct Sample {
  int demo = 0, step = 0;
  Eigen::Vector2d p;     // absolute position
  double theta_deg = 0;  // absolute orientation
  std::map<std::string, ObservedMove> placed;  // objects moved before, at their current pose
};

// Trace of the population covariance of 2-D points: the |cov| of eq. 5.1.
double positionSpread(const std::vector<Eigen::Vector2d>& d, Eigen::Vector2d* mean) {
  Eigen::Vector2d m = Eigen::Vector2d::Zero();
  for (const auto& v : d) m += v;
  m /= static_cast<double>(d.size());
  double s = 0;
  for (const auto& v : d) s += (v - m).squaredNorm();
  if (mean) *mean = m;
  return s / static_cast<double>(d.size());
}

// Circular mean (degrees) and mean squared wrapped deviation from it (deg^2).
double angleSpread(const std::vector<double>& a_deg, double* mean_deg) {
  double sx = 0, sy = 0;
  for (double a : a_deg) {
    sx += std::cos(degToRad(a));
    sy += std::sin(degToRad(a));
  }
  const double c = radToDeg(std::atan2(sy, sx));
  double md = 0;
  for (double a : a_deg) md += wrapAngle_deg(a - c);
  md /= static_cast<double>(a_deg.size());
  const double m = wrapAngle_deg(c + md);
  double s = 0;
  for (double a : a_deg) s += std::pow(wrapAngle_deg(a - m), 2);
  if (mean_deg) *mean_deg = m;
  return s / static_cast<double>(a_deg.size());
}

// Objects that were placed before every sample of the cluster (candidates of eq. 5.1).
std::vector<std::string> commonReferences(const std::vector<const Sample*>& cluster,
                                          const std::vector<std::string>& object_order) {
  std::vector<std::string> refs;
  for (const std::string& j : object_order) {
    bool all = true;
    for (const Sample* s : cluster)
      if (!s->placed.count(j)) all = false;
    if (all) refs.push_back(j);
  }
  return refs;
}

struct ClusterChoice {
  std::optional<std::string> pos_ref, ori_ref;
  Eigen::Vector2d pos = Eigen::Vector2d::Zero();
  double theta_deg = 0, pos_var = 0, ori_var = 0;
};

// Eq. 5.1 for one cluster: the reference (absolute first, ties keep absolute) with the least
// position spread, and separately the one with the least orientation spread.
ClusterChoice chooseReferences(const std::vector<const Sample*>& cluster,
                               const std::vector<std::string>& object_order) {
  ClusterChoice best;
  std::vector<Eigen::Vector2d> d;
  std::vector<double> a;
  for (const Sample* s : cluster) {
    d.push_back(s->p);
    a.push_back(s->theta_deg);
  }
  best.pos_var = positionSpread(d, &best.pos);
  best.ori_var = angleSpread(a, &best.theta_deg);
  constexpr double kTie = 1e-12;
  for (const std::string& j : commonReferences(cluster, object_order)) {
    d.clear();
    a.clear();
    for (const Sample* s : cluster) {
      const ObservedMove& r = s->placed.at(j);
      d.push_back(s->p - Eigen::Vector2d(r.x_m, r.y_m));  // world-frame difference
      a.push_back(wrapAngle_deg(s->theta_deg - r.theta_deg));
    }
    // The reference whose spread is smallest (ties keep the earlier one), for the position
    // and for the orientation separately.
    Eigen::Vector2d m;
    double mt;
    const double pv = positionSpread(d, &m), av = angleSpread(a, &mt);
    if (pv < best.pos_var - kTie) std::tie(best.pos_var, best.pos, best.pos_ref) = std::tie(pv, m, j);
    if (av < best.ori_var - kTie) std::tie(best.ori_var, best.theta_deg, best.ori_ref) = std::tie(av, mt, j);
  }
  return best;
}

}  // namespace

std::vector<DemonstrationRecord> demonstrationsFromSpec(const DemonstrationSet& spec,
                                                        const std::string& where) {
  if (spec.demonstrations_size() == 0) throw Error(where + ": no demonstrations");
  std::vector<DemonstrationRecord> out;
  for (int d = 0; d < spec.demonstrations_size(); ++d) {
    const auto& ds = spec.demonstrations(d);
    const std::string f = where + ": demonstrations[" + std::to_string(d) + "]";
    if (ds.moves_size() == 0) throw Error(f + " has no moves");
    DemonstrationRecord r;
    for (int m = 0; m < ds.moves_size(); ++m)
      r.moves.push_back(moveFrom(ds.moves(m), f + ".moves[" + std::to_string(m) + "]"));
    std::set<std::string> seen;
    for (int m = 0; m < ds.initial_size(); ++m) {
      r.initial.push_back(moveFrom(ds.initial(m), f + ".initial[" + std::to_string(m) + "]"));
      if (!seen.insert(r.initial.back().object).second)
        throw Error(f + ".initial: object '" + r.initial.back().object + "' given twice");
    }
    out.push_back(std::move(r));
  }
  return out;
}

StateGeneration generateStates(const std::vector<DemonstrationRecord>& demos,
                               const StateGenerationOptions& options) {
  if (demos.empty()) throw Error("state generation: no demonstrations");
  if (!(options.min_cluster_distance_m > 0) || options.kmeans_attempts < 1)
    throw Error("state generation: min_cluster_distance_m must be positive, kmeans_attempts >= 1");

  // Samples per object, each with the objects already placed in its demonstration.
  std::vector<std::string> object_order;
  std::map<std::string, std::vector<Sample>> samples;
  size_t max_steps = 0;
  for (size_t d = 0; d < demos.size(); ++d) {
    if (demos[d].moves.empty()) throw Error("state generation: demonstration " + std::to_string(d) + " has no moves");
    max_steps = std::max(max_steps, demos[d].moves.size());
    std::map<std::string, ObservedMove> placed;
    for (size_t t = 0; t < demos[d].moves.size(); ++t) {
      const ObservedMove& m = demos[d].moves[t];
      if (!std::isfinite(m.x_m) || !std::isfinite(m.y_m) || !std::isfinite(m.theta_deg))
        throw Error("state generation: demonstration " + std::to_string(d) + " move " +
                    std::to_string(t) + " has a non-finite pose");
      if (std::find(object_order.begin(), object_order.end(), m.object) == object_order.end())
        object_order.push_back(m.object);
      Sample s;
      s.demo = static_cast<int>(d);
      s.step = static_cast<int>(t);
      s.p = Eigen::Vector2d(m.x_m, m.y_m);
      s.theta_deg = m.theta_deg;
      s.placed = placed;
      s.placed.erase(m.object);  // relative to other objects only
      samples[m.object].push_back(std::move(s));
      placed[m.object] = m;
    }
  }

  struct Cluster {
    std::string object;
    ClusterChoice choice;
    std::vector<const Sample*> members;
    std::pair<int, int> first{0, 0};  // (step, demo) of its earliest member, for labelling
  };
  std::vector<Cluster> clusters;
  for (const std::string& obj : object_order) {
    const std::vector<Sample>& ss = samples[obj];
    const int n = static_cast<int>(ss.size());
    int max_moves = 0;
    std::map<int, int> per_demo;
    for (const Sample& s : ss) max_moves = std::max(max_moves, ++per_demo[s.demo]);
    const int c_max = std::min(n, std::max(static_cast<int>(demos.size()), max_moves));
    cv::Mat points(n, 2, CV_32F);
    for (int k = 0; k < n; ++k) {
      points.at<float>(k, 0) = static_cast<float>(ss[k].p.x());
      points.at<float>(k, 1) = static_cast<float>(ss[k].p.y());
    }
    double best_cost = std::numeric_limits<double>::infinity();
    std::vector<std::vector<const Sample*>> best_groups;
    std::vector<ClusterChoice> best_choices;
    for (int c = 1; c <= c_max; ++c) {  // eq. 5.2: c in [1, N_demo]
      std::vector<int> assign(n, 0);
      if (c > 1) {
        cv::theRNG().state = options.seed;
        cv::Mat labels, centers;
        cv::kmeans(points, c, labels,
                   cv::TermCriteria(cv::TermCriteria::EPS + cv::TermCriteria::COUNT, 100, 1e-10),
                   options.kmeans_attempts, cv::KMEANS_PP_CENTERS, centers);
        for (int k = 0; k < n; ++k) assign[k] = labels.at<int>(k);
      }
      std::vector<std::vector<const Sample*>> groups(c);
      for (int k = 0; k < n; ++k) groups[assign[k]].push_back(&ss[k]);
      if (std::any_of(groups.begin(), groups.end(), [](const auto& g) { return g.empty(); })) continue;
      // Clusters may not lie closer than the threshold: compared in the absolute frame and
      // in every reference frame both clusters could use (else a relative placement whose
      // reference moved around would split into one cluster per demonstration).
      auto centroidIn = [](const std::vector<const Sample*>& g, const std::string& frame) {
        Eigen::Vector2d m = Eigen::Vector2d::Zero();
        for (const Sample* s : g) {
          m += s->p;
          if (!frame.empty()) m -= Eigen::Vector2d(s->placed.at(frame).x_m, s->placed.at(frame).y_m);
        }
        return Eigen::Vector2d(m / static_cast<double>(g.size()));
      };
      std::vector<std::vector<std::string>> frames;
      for (const auto& g : groups) frames.push_back(commonReferences(g, object_order));
      bool apart = true;
      for (int a = 0; a < c && apart; ++a)
        for (int b = a + 1; b < c && apart; ++b) {
          std::vector<std::string> shared = {""};
          for (const std::string& f : frames[a])
            if (std::find(frames[b].begin(), frames[b].end(), f) != frames[b].end()) shared.push_back(f);
          for (const std::string& f : shared)
            if ((centroidIn(groups[a], f) - centroidIn(groups[b], f)).norm() <
                options.min_cluster_distance_m)
              apart = false;
        }
      if (!apart) continue;
      std::vector<ClusterChoice> choices;
      double cost = 0;  // max over clusters of the best |cov| (eq. 5.2)
      for (const auto& g : groups) {
        choices.push_back(chooseReferences(g, object_order));
        cost = std::max(cost, choices.back().pos_var);
      }
      if (cost < best_cost - 1e-15) {
        best_cost = cost;
        best_groups = groups;
        best_choices = choices;
      }
    }
    for (size_t k = 0; k < best_groups.size(); ++k) {
      Cluster cl;
      cl.object = obj;
      cl.choice = best_choices[k];
      cl.members = best_groups[k];
      cl.first = {std::numeric_limits<int>::max(), 0};
      for (const Sample* s : cl.members) cl.first = std::min(cl.first, std::pair{s->step, s->demo});
      clusters.push_back(std::move(cl));
    }
  }

  // Labels by (step, demonstration) of first appearance.
  std::stable_sort(clusters.begin(), clusters.end(),
                   [](const Cluster& a, const Cluster& b) { return a.first < b.first; });
  StateGeneration out;
  out.sequences.assign(demos.size(), {});
  for (size_t d = 0; d < demos.size(); ++d) out.sequences[d].resize(demos[d].moves.size());
  for (size_t k = 0; k < clusters.size(); ++k) {
    const Cluster& cl = clusters[k];
    GeneratedState st;
    st.id = label(static_cast<int>(k));
    st.object = cl.object;
    st.position_relative_to = cl.choice.pos_ref;
    st.orientation_relative_to = cl.choice.ori_ref;
    st.x_m = cl.choice.pos.x();
    st.y_m = cl.choice.pos.y();
    st.theta_deg = cl.choice.theta_deg;
    st.position_variance_m2 = cl.choice.pos_var;
    st.orientation_variance_deg2 = cl.choice.ori_var;
    st.samples = static_cast<int>(cl.members.size());
    for (const Sample* s : cl.members) out.sequences[s->demo][s->step] = st.id;
    out.states.push_back(std::move(st));
  }
  return out;
}

}  // namespace apprentice::task
