#include "host/mapping/map_file.h"

#include <cmath>
#include <set>
#include <sstream>
#include <unordered_map>

#include "common/error.h"
#include "common/files.h"

namespace apprentice::mapping {
namespace pb = ::apprentice::map;
namespace {

pb::Pose2 poseToProto(const Pose2& p) {
  pb::Pose2 out;
  out.set_x_m(p.x_m);
  out.set_y_m(p.y_m);
  out.set_theta_rad(p.theta_rad);
  return out;
}

Pose2 poseFromProto(const pb::Pose2& p) { return {p.x_m(), p.y_m(), p.theta_rad()}; }

// Reads a map message, each fault an Error starting "map <where>: ".
class Reader {
 public:
  Reader(const pb::Map& msg, const std::string& where) : msg_(msg), prefix_("map " + where + ": ") {}

  HomeMap read() {
    HomeMap out;
    if (msg_.home_id().empty()) fail("no home_id: every map names the home it is of");
    out.home_id = msg_.home_id();
    out.home_name = msg_.home_name();
    readNodes(out.graph);
    readEdges(out.graph);
    readRooms(out.graph);
    for (int i = 0; i < msg_.objects_size(); ++i) out.objects.push_back(readObject(i));
    if (msg_.has_grid()) out.grid = readGrid();
    return out;
  }

 private:
  [[noreturn]] void fail(const std::string& what) const { throw Error(prefix_ + what); }

  OccupancyGrid readGrid() const {
    const pb::OccupancyGrid& g = msg_.grid();
    if (!(g.resolution_m() > 0) || !std::isfinite(g.resolution_m()))
      fail("grid resolution_m is " + std::to_string(g.resolution_m()) + " (must be > 0)");
    if (!std::isfinite(g.origin().x_m()) || !std::isfinite(g.origin().y_m())) fail("grid origin is not finite");
    const uint64_t cells = static_cast<uint64_t>(g.width()) * g.height();
    if (g.width() == 0 || g.height() == 0 || cells > 100000000ull)
      fail("grid is " + std::to_string(g.width()) + " x " + std::to_string(g.height()) + " cells");
    if (static_cast<uint64_t>(g.log_odds_size()) != cells)
      fail("grid has " + std::to_string(g.log_odds_size()) + " log_odds for " + std::to_string(g.width()) +
           " x " + std::to_string(g.height()) + " cells");
    const bool hits = g.hit_count_size() > 0 || g.hit_sum_dx_m_size() > 0 || g.hit_sum_dy_m_size() > 0;
    if (hits && (static_cast<uint64_t>(g.hit_count_size()) != cells ||
                 static_cast<uint64_t>(g.hit_sum_dx_m_size()) != cells ||
                 static_cast<uint64_t>(g.hit_sum_dy_m_size()) != cells))
      fail("grid hit_count, hit_sum_dx_m and hit_sum_dy_m must each have " + std::to_string(cells) +
           " values or none");
    auto finite = [&](const google::protobuf::RepeatedField<float>& v, const char* name) {
      for (int i = 0; i < v.size(); ++i)
        if (!std::isfinite(v[i])) fail(std::string("grid ") + name + "[" + std::to_string(i) + "] is not finite");
      return std::vector<float>(v.begin(), v.end());
    };
    GridParams params;
    params.resolution_m = g.resolution_m();
    OccupancyGrid out(Eigen::Vector2d(g.origin().x_m(), g.origin().y_m()), static_cast<int>(g.width()),
                      static_cast<int>(g.height()), finite(g.log_odds(), "log_odds"), params);
    if (hits)
      out.setHits(finite(g.hit_count(), "hit_count"), finite(g.hit_sum_dx_m(), "hit_sum_dx_m"),
                  finite(g.hit_sum_dy_m(), "hit_sum_dy_m"));
    return out;
  }

  void readNodes(NavigationGraph& g) {
    for (int i = 0; i < msg_.nodes_size(); ++i) {
      const pb::Node& n = msg_.nodes(i);
      const std::string name = "node " + std::to_string(n.id());
      if (auto [it, fresh] = index_of_.emplace(n.id(), i); !fresh) {
        std::ostringstream m;
        m << "node id " << n.id() << " listed twice (entries " << it->second << " and " << i
          << " of nodes)";
        fail(m.str());
      }
      if (!n.has_pose()) fail(name + ": no pose");
      const Pose2 pose = poseFromProto(n.pose());
      requireFinite(pose, prefix_ + name);
      g.addNode(pose, n.door());
      renumbered_ |= n.id() != static_cast<uint32_t>(i);
    }
  }

  void readEdges(NavigationGraph& g) {
    std::unordered_map<uint64_t, int> seen;  // (a, b) with a < b -> edge entry
    for (int k = 0; k < msg_.edges_size(); ++k) {
      const pb::Edge& e = msg_.edges(k);
      const std::string name = "edge " + std::to_string(k);
      const int a = node(e.a(), name), b = node(e.b(), name);
      if (a == b) fail(name + ": joins node " + std::to_string(e.a()) + " to itself");
      const uint64_t key = (uint64_t(std::min(a, b)) << 32) | uint32_t(std::max(a, b));
      if (auto [it, fresh] = seen.emplace(key, k); !fresh) {
        std::ostringstream m;
        m << name << ": nodes " << e.a() << " and " << e.b() << " are joined by edge " << it->second
          << " already: listed twice";
        fail(m.str());
      }
      g.addEdge(a, b);
    }
  }

  void readRooms(NavigationGraph& g) {
    std::set<std::string> listed;
    for (int r = 0; r < msg_.rooms_size(); ++r) {
      const std::string& label = msg_.rooms(r).label();
      if (label.empty()) fail("room " + std::to_string(r) + ": empty label");
      if (!listed.insert(label).second) fail("room label '" + label + "' listed twice");
    }
    std::vector<RoomLabel> labels;
    for (int i = 0; i < msg_.nodes_size(); ++i) {
      const pb::Node& n = msg_.nodes(i);
      if (n.room().empty()) continue;
      const std::string name = "node " + std::to_string(n.id());
      if (n.door())
        fail("door " + name + " has room label '" + n.room() + "': a door belongs to no room");
      if (!listed.count(n.room())) {
        std::string known;
        for (const auto& l : listed) known += (known.empty() ? "" : ", ") + l;
        fail(name + ": room label '" + n.room() + "' is unknown (rooms: " +
             (known.empty() ? "none" : known) + ")");
      }
      labels.push_back({i, n.room()});
    }
    try {
      g.partitionRooms(labels);
    } catch (const Error& e) {
      fail(std::string(e.what()) + (renumbered_ ? " (nodes numbered in file order)" : ""));
    }
    // Every node of a named room carries its name, and every listed room has nodes.
    std::set<std::string> used;
    for (int i = 0; i < g.nodeCount(); ++i) {
      const int room = g.roomOf(i);
      if (room < 0) continue;
      const std::string& label = g.rooms()[room].label;
      used.insert(label);
      if (!label.empty() && msg_.nodes(i).room().empty())
        fail("node " + std::to_string(msg_.nodes(i).id()) + " is in room '" + label +
             "' but has no room label");
    }
    for (const auto& l : listed)
      if (!used.count(l)) fail("room '" + l + "' is listed but no node is in it");
  }

  MapObject readObject(int i) {
    const pb::Object& o = msg_.objects(i);
    if (o.name().empty()) fail("object " + std::to_string(i) + ": no name");
    const std::string name = "object " + std::to_string(i) + " '" + o.name() + "'";
    MapObject out;
    out.name = o.name();
    for (int j = 0; j < o.detections_size(); ++j) {
      const pb::Detection& d = o.detections(j);
      const std::string det = name + ": detection " + std::to_string(j);
      Detection x;
      x.node = node(d.node(), det);
      if (!d.has_robot_pose()) fail(det + ": no robot_pose");
      x.robot_pose = poseFromProto(d.robot_pose());
      requireFinite(x.robot_pose, prefix_ + det);
      x.bearing_rad = d.bearing_rad();
      x.time_s = d.time_s();
      if (!std::isfinite(x.bearing_rad)) fail(det + ": bearing_rad is " + number(x.bearing_rad));
      if (!std::isfinite(x.time_s) || x.time_s < 0)
        fail(det + ": time_s is " + number(x.time_s) + "; it must be >= 0");
      out.detections.push_back(x);
    }
    if (o.has_position()) {
      const Eigen::Vector2d p(o.position().x_m(), o.position().y_m());
      if (!std::isfinite(p.x())) fail(name + ": position x_m is " + number(p.x()));
      if (!std::isfinite(p.y())) fail(name + ": position y_m is " + number(p.y()));
      out.position_m = p;
    }
    return out;
  }

  // The graph index of a node id the file refers to.
  int node(uint32_t id, const std::string& who) const {
    const auto it = index_of_.find(id);
    if (it == index_of_.end()) fail(who + ": node " + std::to_string(id) + " does not exist");
    return it->second;
  }

  static std::string number(double v) {
    std::ostringstream s;
    s << v;
    return s.str();
  }

  const pb::Map& msg_;
  const std::string prefix_;
  std::unordered_map<uint32_t, int> index_of_;
  bool renumbered_ = false;
};

}  // namespace

pb::Map toProto(const HomeMap& map) {
  pb::Map out;
  out.set_home_id(map.home_id);
  out.set_home_name(map.home_name);
  const NavigationGraph& g = map.graph;
  for (int i = 0; i < g.nodeCount(); ++i) {
    pb::Node* n = out.add_nodes();
    n->set_id(static_cast<uint32_t>(i));
    *n->mutable_pose() = poseToProto(g.node(i).pose);
    n->set_door(g.node(i).door);
    if (const int room = g.roomOf(i); room >= 0) n->set_room(g.rooms()[room].label);
  }
  for (const auto& e : g.edges()) {
    pb::Edge* x = out.add_edges();
    x->set_a(static_cast<uint32_t>(e.a));
    x->set_b(static_cast<uint32_t>(e.b));
  }
  for (const Room& r : g.rooms())
    if (!r.label.empty()) out.add_rooms()->set_label(r.label);
  for (const MapObject& o : map.objects) {
    pb::Object* x = out.add_objects();
    x->set_name(o.name);
    for (const Detection& d : o.detections) {
      pb::Detection* y = x->add_detections();
      y->set_node(static_cast<uint32_t>(d.node));
      *y->mutable_robot_pose() = poseToProto(d.robot_pose);
      y->set_bearing_rad(d.bearing_rad);
      y->set_time_s(d.time_s);
    }
    if (o.position_m) {
      x->mutable_position()->set_x_m(o.position_m->x());
      x->mutable_position()->set_y_m(o.position_m->y());
    }
  }
  if (map.grid) {
    const OccupancyGrid& g = *map.grid;
    pb::OccupancyGrid* x = out.mutable_grid();
    x->set_resolution_m(g.resolution_m());
    x->mutable_origin()->set_x_m(g.origin_m().x());
    x->mutable_origin()->set_y_m(g.origin_m().y());
    x->set_width(static_cast<uint32_t>(g.width()));
    x->set_height(static_cast<uint32_t>(g.height()));
    x->mutable_log_odds()->Add(g.cells().begin(), g.cells().end());
    x->mutable_hit_count()->Add(g.hitCounts().begin(), g.hitCounts().end());
    x->mutable_hit_sum_dx_m()->Add(g.hitOffsetsX().begin(), g.hitOffsetsX().end());
    x->mutable_hit_sum_dy_m()->Add(g.hitOffsetsY().begin(), g.hitOffsetsY().end());
  }
  return out;
}

HomeMap fromProto(const pb::Map& msg, const std::string& where) { return Reader(msg, where).read(); }

void saveMap(const std::string& path, const HomeMap& map) { writeProtoFile(path, toProto(map)); }

HomeMap loadMap(const std::string& path) {
  pb::Map msg;
  readProtoFile(path, msg);
  return fromProto(msg, path);
}

HomeMap loadMapOfHome(const std::string& path, const std::string& home_id) {
  HomeMap map = loadMap(path);
  requireHome(map, home_id, path);
  return map;
}

}  // namespace apprentice::mapping
