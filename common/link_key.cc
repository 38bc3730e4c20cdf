#include "common/link_key.h"

#include <arpa/inet.h>
#include <fcntl.h>
#include <sys/random.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cctype>
#include <cerrno>
#include <cstring>

#include "common/error.h"
#include "common/files.h"

namespace apprentice {
namespace {

constexpr size_t kMinBytes = 16, kMaxBytes = 64;

int hexDigit(char c) {
  if (c >= '0' && c <= '9') return c - '0';
  if (c >= 'a' && c <= 'f') return c - 'a' + 10;
  if (c >= 'A' && c <= 'F') return c - 'A' + 10;
  return -1;
}

}  // namespace

std::vector<uint8_t> readLinkKeyFile(const std::string& path) {
  struct stat st {};
  if (stat(path.c_str(), &st) != 0)
    throw Error("link key " + path + ": cannot read: " + std::strerror(errno));
  if (!S_ISREG(st.st_mode)) throw Error("link key " + path + ": not a regular file");
  if (st.st_mode & (S_IRWXG | S_IRWXO)) {
    char mode[8];
    std::snprintf(mode, sizeof(mode), "%04o", unsigned(st.st_mode & 07777));
    throw Error("link key " + path + ": other users may read it (mode " + mode + "); chmod 600 " + path);
  }
  const std::string text = readFile(path);
  std::vector<uint8_t> key;
  int high = -1;
  for (size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (std::isspace(static_cast<unsigned char>(c))) continue;
    const int d = hexDigit(c);
    if (d < 0)
      throw Error("link key " + path + ": character " + std::to_string(i + 1) +
                  " is not a hex digit (the file holds the key as 32 to 128 hex digits)");
    if (high < 0) {
      high = d;
    } else {
      key.push_back(uint8_t(high << 4 | d));
      high = -1;
    }
  }
  if (high >= 0) throw Error("link key " + path + ": an odd number of hex digits");
  if (key.size() < kMinBytes || key.size() > kMaxBytes)
    throw Error("link key " + path + ": " + std::to_string(key.size()) +
                " bytes; a link key has 16 to 64 (32 to 128 hex digits)");
  return key;
}

void writeNewLinkKeyFile(const std::string& path) {
  uint8_t key[32];
  size_t done = 0;
  while (done < sizeof(key)) {
    const ssize_t got = getrandom(key + done, sizeof(key) - done, 0);
    if (got <= 0) throw Error("link key " + path + ": no random bytes from the kernel: " + std::strerror(errno));
    done += size_t(got);
  }
  std::string text;
  static const char* digits = "0123456789abcdef";
  for (uint8_t b : key) {
    text += digits[b >> 4];
    text += digits[b & 15];
  }
  text += '\n';
  const int fd = open(path.c_str(), O_WRONLY | O_CREAT | O_EXCL, 0600);
  if (fd < 0) throw Error("link key " + path + ": cannot create: " + std::strerror(errno));
  const bool ok = write(fd, text.data(), text.size()) == ssize_t(text.size()) && fsync(fd) == 0;
  close(fd);
  if (!ok) {
    unlink(path.c_str());
    throw Error("link key " + path + ": cannot write");
  }
}

bool isLoopbackHost(const std::string& host_in) {
  std::string host = host_in;
  if (host.size() >= 2 && host.front() == '[' && host.back() == ']') host = host.substr(1, host.size() - 2);
  if (host == "localhost") return true;
  in_addr v4{};
  if (inet_pton(AF_INET, host.c_str(), &v4) == 1) return (ntohl(v4.s_addr) >> 24) == 127;
  in6_addr v6{};
  if (inet_pton(AF_INET6, host.c_str(), &v6) == 1) return IN6_IS_ADDR_LOOPBACK(&v6);
  return false;
}

}  // namespace apprentice
