// Reading and atomically writing host data files (DESIGN.md: temp file, fsync, rename).
#pragma once
#include <string>

namespace google::protobuf { class Message; class Struct; }

namespace apprentice {

/// Whole file as bytes; throws Error naming the path if it cannot be read.
std::string readFile(const std::string& path);

/// Writes bytes to path atomically: path.tmp, fsync, rename over path, fsync the directory.
/// Throws Error naming the path on failure; the old file is untouched then.
void writeFileAtomic(const std::string& path, const std::string& bytes);

/// Parses a binary protobuf file into msg; throws Error naming the path when it is not one.
void readProtoFile(const std::string& path, google::protobuf::Message& msg);
/// Serializes msg and writes it atomically.
void writeProtoFile(const std::string& path, const google::protobuf::Message& msg);

/// Parses protobuf-JSON text into msg (unknown fields rejected); throws Error with the
/// parser's message, prefixed by `where` (a path or "stdin").
void parseJson(const std::string& text, google::protobuf::Message& msg, const std::string& where);
/// readFile + parseJson.
void readJsonFile(const std::string& path, google::protobuf::Message& msg);
/// msg as protobuf JSON; field names as written in the .proto (snake_case), defaults included.
std::string toJson(const google::protobuf::Message& msg, bool pretty = true);
/// Writes toJson(msg) atomically.
void writeJsonFile(const std::string& path, const google::protobuf::Message& msg);

/// Parses any JSON document into a google.protobuf.Struct-shaped Value tree; the root must be
/// an object. For files whose layout an issue fixes and that a typed message cannot express.
void readJsonStruct(const std::string& path, google::protobuf::Struct& out);

}  // namespace apprentice
