// How the apprentice command prints its results: a report message (proto/*_report.proto) as
// JSON with --json, else the command's short text form of the same report.
#pragma once
#include <string>

#include <google/protobuf/message.h>

namespace apprentice::cli {

/// The report as pretty JSON: protobuf's JSON mapping with the .proto field names and every
/// field printed (zeros and false included), plus the rules of proto/report.proto (an unset
/// wrapper field prints null, a json_inline field's keys join the enclosing object). Throws
/// apprentice::Error if the message cannot be printed (an inlined key clashing with another).
std::string reportJson(const google::protobuf::Message& report);

/// Prints one result on stdout: reportJson(report) when json is true, else text; a newline
/// ends it. Every command's output goes through here, so --json output is one JSON document.
void printReport(const google::protobuf::Message& report, bool json, const std::string& text);

/// Prints text (a command that has no JSON form) the same way.
void printText(const std::string& text);

}  // namespace apprentice::cli
