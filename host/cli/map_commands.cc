// `apprentice map follow` and `apprentice map show`: the service robot's map (thesis ch. 6).
// follow: the robot follows the simulated person through the simulated home, mapping with SLAM
// from its own sensors (laser, wheel encoders, person detector) and building the navigation
// graph with door nodes and the room names the person gives (6.2); the map file is written and
// the tour reported, with the SLAM error against the simulator's truth as scoring only.
// show: what a map file holds, and with --plot the map drawn as figs. 6.5, 6.6 and 6.8.
#include <cctype>
#include <cmath>
#include <filesystem>
#include <memory>
#include <sstream>
#include <string>

#include <CLI/CLI.hpp>

#include "common/error.h"
#include "host/cli/home_tour.h"
#include "host/cli/registry.h"
#include "host/cli/report_output.h"
#include "host/mapping/map_file.h"
#include "host/mapping/map_plot.h"
#include "host/vision/image_io.h"
#include "proto/map_report.pb.h"

namespace apprentice::cli {
namespace {

namespace mp = apprentice::mapping;
namespace pb = apprentice::map;

// The default home, looked for from the current directory first, then in the source tree this
// program was built from (so that it runs from anywhere in a build).
constexpr const char* kDefaultHome = "examples/home/default_home.json";

std::string defaultHome() {
  if (std::filesystem::exists(kDefaultHome)) return kDefaultHome;
  const std::string built = std::string(APPRENTICE_EXAMPLES_DIR) + "/home/default_home.json";
  return std::filesystem::exists(built) ? built : kDefaultHome;
}

std::string count(uint32_t n, const std::string& one, const std::string& many) {
  return std::to_string(n) + " " + (n == 1 ? one : many);
}

void fillRooms(const mp::NavigationGraph& g, google::protobuf::RepeatedPtrField<pb::MapRoomReport>* out) {
  for (const auto& r : g.rooms()) {
    auto* room = out->Add();
    room->set_label(r.label);
    for (int n : r.nodes) room->add_nodes(static_cast<uint32_t>(n));
    for (int n : r.doors) room->add_doors(static_cast<uint32_t>(n));
  }
}

uint32_t doorCount(const mp::NavigationGraph& g) {
  uint32_t doors = 0;
  for (const auto& n : g.nodes()) doors += n.door ? 1 : 0;
  return doors;
}

void fillGrid(const mp::HomeMap& map, pb::MapGridReport* out) {
  if (!map.grid) return;
  const auto& grid = *map.grid;
  out->set_width(static_cast<uint32_t>(grid.width()));
  out->set_height(static_cast<uint32_t>(grid.height()));
  out->set_resolution_m(grid.resolution_m());
  uint32_t occupied = 0, free = 0;
  for (int j = 0; j < grid.height(); ++j)
    for (int i = 0; i < grid.width(); ++i) occupied += grid.occupied(i, j), free += grid.free(i, j);
  out->set_occupied_cells(occupied);
  out->set_free_cells(free);
}

std::string roomsText(const google::protobuf::RepeatedPtrField<pb::MapRoomReport>& rooms) {
  std::ostringstream t;
  for (const auto& r : rooms) {
    t << "\n  room '" << r.label() << "': " << count(static_cast<uint32_t>(r.nodes_size()), "node", "nodes");
    for (int i = 0; i < r.nodes_size(); ++i) t << (i ? " " : " (") << r.nodes(i) << (i + 1 == r.nodes_size() ? ")" : "");
    t << ", door nodes";
    if (r.doors_size() == 0) t << " none";
    for (uint32_t d : r.doors()) t << " " << d;
  }
  return t.str();
}

// An output file's directory must exist: said before a tour of a minute rather than after it.
void requireDirectoryOf(const std::string& path, const char* option) {
  const std::filesystem::path dir = std::filesystem::path(path).parent_path();
  if (!dir.empty() && !std::filesystem::is_directory(dir))
    throw Error(std::string(option) + " " + path + ": the directory " + dir.string() + " does not exist");
}

// The image types the plot may be written as, by the file name's ending.
void requireImageName(const std::string& path) {
  std::string ext = std::filesystem::path(path).extension().string();
  for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  if (ext != ".png" && ext != ".jpg" && ext != ".jpeg" && ext != ".bmp" && ext != ".tif" && ext != ".tiff")
    throw Error("--plot " + path + ": not an image file name (end it in .png, .jpg, .bmp or .tif)");
  requireDirectoryOf(path, "--plot");
}

// ---- map follow ---------------------------------------------------------------------------

struct FollowArgs {
  std::string out;
  std::string home;
  std::string route = "patrol";
  uint32_t seed = 1;
  bool json = false;
};

std::string followText(const pb::MapFollowReport& r) {
  std::ostringstream t;
  t.setf(std::ios::fixed);
  t.precision(1);
  t << "map follow: home '" << r.home_id() << "'" << (r.home_name().empty() ? "" : " (" + r.home_name() + ")")
    << ", route '" << r.route() << "', seed " << r.seed() << ": wrote " << r.out();
  t << "\ngraph: " << count(r.nodes(), "node", "nodes") << ", " << count(r.edges(), "edge", "edges") << ", "
    << count(r.doors(), "door node", "door nodes") << ", "
    << count(static_cast<uint32_t>(r.rooms_size()), "room", "rooms") << roomsText(r.rooms());
  t << "\ntour: " << r.duration_s() << " s; the robot travelled " << r.distance_travelled_m()
    << " m by its own estimate, the person walked " << r.person_walked_m() << " m; " << r.bumps()
    << " bumps, " << r.distrusted_matches() << " distrusted scan matches";
  t.precision(2);
  t << "\ngrid: " << r.grid().width() << " x " << r.grid().height() << " cells of " << r.grid().resolution_m()
    << " m, " << r.grid().occupied_cells() << " occupied, " << r.grid().free_cells() << " free";
  const auto& s = r.scoring();
  t.precision(1);
  t << "\nscoring against the simulator's truth (the robot never reads it): SLAM position error mean "
    << 100 * s.position_error_mean_m() << " cm, rms " << 100 * s.position_error_rms_m() << ", p95 "
    << 100 * s.position_error_p95_m() << ", max " << 100 * s.position_error_max_m() << " cm; heading error mean ";
  t.precision(2);
  t << s.heading_error_mean_deg() << " deg, max " << s.heading_error_max_deg() << " deg over " << s.scans()
    << " scans; true distance ";
  t.precision(1);
  t << s.true_distance_m() << " m; " << s.room_nodes_in_labelled_room() << " of " << s.room_nodes()
    << " room nodes lie in the room their label names";
  for (const auto& m : s.misplaced_nodes()) t << "\n  " << m;
  return t.str();
}

void runFollow(const FollowArgs& a) {
  requireDirectoryOf(a.out, "--out");
  const std::string home_path = a.home.empty() ? defaultHome() : a.home;
  const auto home = sim::home::loadHome(home_path);
  const tour::TourRoute route = tour::resolveRoute(home, a.route);
  tour::TourConfig cfg;
  cfg.route = route.name;
  cfg.seed = a.seed;
  const tour::TourOutcome tour = tour::runTour(route.plan, cfg);
  if (!tour.finished) {
    std::ostringstream s;
    s << "map follow: the tour of route '" << route.name << "' did not finish within " << cfg.max_time_s
      << " s of simulated time (the base stuck after " << tour.bumps << " bumps?)";
    throw Error(s.str());
  }
  mp::HomeMap map;
  try {
    map = tour::mapOfTour(route.plan, tour);
  } catch (const Error& e) {
    throw Error(std::string("map follow: the person's remarks do not fit the graph: ") + e.what());
  }
  mp::saveMap(a.out, map);

  pb::MapFollowReport r;
  r.set_out(a.out);
  r.set_home(home_path);
  r.set_home_id(map.home_id);
  r.set_home_name(map.home_name);
  r.set_route(route.name);
  r.set_seed(a.seed);
  r.set_nodes(static_cast<uint32_t>(map.graph.nodeCount()));
  r.set_edges(static_cast<uint32_t>(map.graph.edges().size()));
  r.set_doors(doorCount(map.graph));
  fillRooms(map.graph, r.mutable_rooms());
  r.set_distance_travelled_m(tour::pathLength_m(tour.estimate));
  r.set_person_walked_m(tour.walked_m);
  r.set_duration_s(tour.time_s);
  r.set_bumps(static_cast<uint32_t>(tour.bumps));
  r.set_distrusted_matches(static_cast<uint32_t>(tour.rejected_matches));
  fillGrid(map, r.mutable_grid());

  // Scoring: the truth is read here, after the robot is done, and nowhere else.
  std::vector<double> position, heading;
  for (size_t i = 0; i < tour.truth.size(); ++i) {
    position.push_back(tour.positionError_m(i));
    heading.push_back(tour.headingError_rad(i) * 180 / M_PI);
  }
  const tour::ErrorStats p = tour::errorStats(position), h = tour::errorStats(heading);
  const tour::RoomScore rooms = tour::scoreRooms(route.plan, map.graph);
  auto* s = r.mutable_scoring();
  s->set_scans(static_cast<uint32_t>(tour.truth.size()));
  s->set_position_error_mean_m(p.mean);
  s->set_position_error_rms_m(p.rms);
  s->set_position_error_p95_m(p.p95);
  s->set_position_error_max_m(p.max);
  s->set_heading_error_mean_deg(h.mean);
  s->set_heading_error_max_deg(h.max);
  s->set_true_distance_m(tour::pathLength_m(tour.truth));
  s->set_room_nodes(static_cast<uint32_t>(rooms.room_nodes));
  s->set_room_nodes_in_labelled_room(static_cast<uint32_t>(rooms.in_labelled_room));
  for (const auto& m : rooms.misplaced) s->add_misplaced_nodes(m);
  printReport(r, a.json, followText(r));
}

// ---- map show -----------------------------------------------------------------------------

struct ShowArgs {
  std::string map;
  std::string plot;
  std::string home;
  bool node_ids = false;
  bool json = false;
};

std::string showText(const pb::MapShowReport& r) {
  std::ostringstream t;
  t << "map " << r.map() << ": home '" << r.home_id() << "'"
    << (r.home_name().empty() ? "" : " (" + r.home_name() + ")") << ", " << count(r.nodes(), "node", "nodes") << ", "
    << count(r.edges(), "edge", "edges") << ", " << count(r.doors(), "door node", "door nodes") << ", "
    << count(static_cast<uint32_t>(r.rooms_size()), "room", "rooms");
  if (r.grid().width() > 0)
    t << ", grid " << r.grid().width() << " x " << r.grid().height() << " cells of " << r.grid().resolution_m() << " m";
  else
    t << ", no grid";
  t << roomsText(r.rooms());
  if (r.objects_size() == 0) t << "\nobjects: none";
  for (const auto& o : r.objects()) {
    t << "\n  object '" << o.name() << "' in " << (o.room().empty() ? "no known room" : "'" + o.room() + "'") << ", "
      << count(o.detections(), "detection", "detections");
    if (o.has_x_m()) {
      t.setf(std::ios::fixed);
      t.precision(2);
      t << ", at (" << o.x_m().value() << ", " << o.y_m().value() << ")";
      t.unsetf(std::ios::fixed);
    } else {
      t << ", position not known";
    }
  }
  if (!r.plot().empty()) t << "\nplot: " << r.plot();
  return t.str();
}

void runShow(const ShowArgs& a) {
  if (!a.plot.empty()) requireImageName(a.plot);
  mp::HomeMap map;
  if (a.home.empty()) {
    map = mp::loadMap(a.map);
  } else {
    const auto home = sim::home::loadHome(a.home);
    map = mp::loadMapOfHome(a.map, home.id());
  }
  pb::MapShowReport r;
  r.set_map(a.map);
  r.set_home_id(map.home_id);
  r.set_home_name(map.home_name);
  r.set_nodes(static_cast<uint32_t>(map.graph.nodeCount()));
  r.set_edges(static_cast<uint32_t>(map.graph.edges().size()));
  r.set_doors(doorCount(map.graph));
  fillRooms(map.graph, r.mutable_rooms());
  for (const auto& o : map.objects) {
    auto* obj = r.add_objects();
    obj->set_name(o.name);
    const int room = mp::roomOfObject(map, o);
    if (room >= 0) obj->set_room(map.graph.rooms()[static_cast<size_t>(room)].label);
    obj->set_detections(static_cast<uint32_t>(o.detections.size()));
    if (o.position_m) {
      obj->mutable_x_m()->set_value(o.position_m->x());
      obj->mutable_y_m()->set_value(o.position_m->y());
    }
  }
  fillGrid(map, r.mutable_grid());
  if (!a.plot.empty()) {
    mp::MapPlotParams params;
    params.node_ids = a.node_ids;
    vision::writeImage(a.plot, mp::drawMap(map, params).image);
    r.set_plot(a.plot);
  }
  printReport(r, a.json, showText(r));
}

CommandRegistrar reg([](CLI::App& root) {
  CLI::App* map_cmd = subcommandGroup(
      root, "map", "the service robot's map (thesis ch. 6): taught by following a person, shown and drawn");

  auto f = std::make_shared<FollowArgs>();
  auto* follow = map_cmd->add_subcommand(
      "follow",
      "follow the simulated person through the simulated home, mapping with SLAM from the robot's laser, "
      "encoders and person detector; the navigation graph gets door nodes and the rooms the person names (6.2)");
  follow->add_option("--out", f->out, "the map file to write (binary apprentice.map.Map)")->required();
  follow->add_option("--home", f->home, "the home scene file (default examples/home/default_home.json)");
  follow->add_option("--route", f->route,
                     "one of the home's routes by name, or a route file (apprentice.home.Route as JSON)")
      ->capture_default_str();
  follow->add_option("--seed", f->seed, "seeds the encoders, the laser and the person detector")
      ->capture_default_str();
  follow->add_flag("--json", f->json, "print JSON");
  follow->callback([f] { runFollow(*f); });

  auto s = std::make_shared<ShowArgs>();
  auto* show = map_cmd->add_subcommand(
      "show", "print a map file: its home, rooms with their nodes and doors, objects; --plot draws it");
  show->add_option("map", s->map, "the map file")->required();
  show->add_option("--plot", s->plot,
                   "draw the grid, the graph, door nodes, rooms coloured and labelled, objects and "
                   "detection rays (figs. 6.5, 6.6, 6.8) to this image (.png, .jpg)");
  show->add_option("--home", s->home, "refuse the map unless it is of this home (a scene file)");
  show->add_flag("--node-ids", s->node_ids, "with --plot, number the nodes");
  show->add_flag("--json", s->json, "print JSON");
  show->callback([s] { runShow(*s); });
});

}  // namespace
}  // namespace apprentice::cli
