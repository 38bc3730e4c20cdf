#include "common/files.h"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <fstream>
#include <sstream>

#include <google/protobuf/message.h>
#include <google/protobuf/struct.pb.h>
#include <google/protobuf/util/json_util.h>

#include "common/error.h"

namespace apprentice {

std::string readFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw Error(path + ": cannot open: " + std::strerror(errno));
  std::ostringstream ss;
  ss << in.rdbuf();
  if (in.bad()) throw Error(path + ": read failed");
  return ss.str();
}

void writeFileAtomic(const std::string& path, const std::string& bytes) {
  const std::string tmp = path + ".tmp";
  int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) throw Error(path + ": cannot create " + tmp + ": " + std::strerror(errno));
  size_t done = 0;
  while (done < bytes.size()) {
    ssize_t n = ::write(fd, bytes.data() + done, bytes.size() - done);
    if (n < 0) {
      if (errno == EINTR) continue;
      int e = errno;
      ::close(fd);
      ::unlink(tmp.c_str());
      throw Error(path + ": write failed: " + std::strerror(e));
    }
    done += static_cast<size_t>(n);
  }
  if (::fsync(fd) != 0 || ::close(fd) != 0) {
    int e = errno;
    ::unlink(tmp.c_str());
    throw Error(path + ": fsync failed: " + std::strerror(e));
  }
  if (::rename(tmp.c_str(), path.c_str()) != 0) {
    int e = errno;
    ::unlink(tmp.c_str());
    throw Error(path + ": rename failed: " + std::strerror(e));
  }
  std::string dir = path.find('/') == std::string::npos ? "." : path.substr(0, path.rfind('/'));
  if (dir.empty()) dir = "/";
  int dfd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (dfd >= 0) {
    ::fsync(dfd);
    ::close(dfd);
  }
}

void readProtoFile(const std::string& path, google::protobuf::Message& msg) {
  const std::string bytes = readFile(path);
  if (!msg.ParseFromString(bytes))
    throw Error(path + ": not a valid " + msg.GetTypeName() + " protobuf file");
}

void writeProtoFile(const std::string& path, const google::protobuf::Message& msg) {
  std::string bytes;
  if (!msg.SerializeToString(&bytes)) throw Error(path + ": cannot serialize " + msg.GetTypeName());
  writeFileAtomic(path, bytes);
}

void parseJson(const std::string& text, google::protobuf::Message& msg, const std::string& where) {
  google::protobuf::util::JsonParseOptions opt;
  opt.ignore_unknown_fields = false;
  auto st = google::protobuf::util::JsonStringToMessage(text, &msg, opt);
  if (!st.ok()) throw Error(where + ": " + std::string(st.message()));
}

void readJsonFile(const std::string& path, google::protobuf::Message& msg) {
  parseJson(readFile(path), msg, path);
}

std::string toJson(const google::protobuf::Message& msg, bool pretty) {
  google::protobuf::util::JsonPrintOptions opt;
  opt.add_whitespace = pretty;
  opt.always_print_primitive_fields = true;
  opt.preserve_proto_field_names = true;
  std::string out;
  auto st = google::protobuf::util::MessageToJsonString(msg, &out, opt);
  if (!st.ok()) throw Error("cannot print " + msg.GetTypeName() + " as JSON: " +
                            std::string(st.message()));
  return out;
}

void writeJsonFile(const std::string& path, const google::protobuf::Message& msg) {
  writeFileAtomic(path, toJson(msg) + "\n");
}

void readJsonStruct(const std::string& path, google::protobuf::Struct& out) {
  parseJson(readFile(path), out, path);
}

}  // namespace apprentice
