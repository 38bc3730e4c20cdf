// The map file: a HomeMap as a binary protobuf (proto/map.proto), written atomically and
// validated when read, each fault a clear error naming the file and the element at fault.
#pragma once
#include <string>

#include "host/mapping/home_map.h"
#include "proto/map.pb.h"

namespace apprentice::mapping {

/// The map as a message: node ids are node indices, each node carries its room's label.
::apprentice::map::Map toProto(const HomeMap& map);

/// The map from a message, after checking it: a home id; node ids unique; poses finite; edges
/// between two different existing nodes, none twice; room labels unique, non-empty and every
/// node's label one of them; door nodes without a label; nodes that the graph puts in one room
/// all carrying the same label, and no label on two rooms; detections at existing nodes with
/// finite poses, bearings and times; finite triangulated positions. Node ids of the file are
/// renumbered 0, 1, ... in file order. Throws Error prefixed with `where`.
HomeMap fromProto(const ::apprentice::map::Map& msg, const std::string& where);

/// Writes the map to path atomically (binary protobuf). Throws Error naming the path.
void saveMap(const std::string& path, const HomeMap& map);

/// Reads and validates a map file (see fromProto). Throws Error naming the path.
HomeMap loadMap(const std::string& path);

/// loadMap, then requireHome: the map of another home is an error.
HomeMap loadMapOfHome(const std::string& path, const std::string& home_id);

}  // namespace apprentice::mapping
