// The link's pre-shared key file (docs/link.md "Authenticated link"): the key as hex digits,
// 32 to 128 of them (16 to 64 bytes), whitespace ignored, readable by its owner only.
// Host and simulated firmware read it the same way.
#pragma once
#include <cstdint>
#include <string>
#include <vector>

namespace apprentice {

/// The key bytes of the key file at path. Throws Error naming the path and what is wrong: it
/// cannot be read, it is readable or writable by group or others, a character is not a hex
/// digit, the digits are odd in number, or the key is shorter than 16 or longer than 64 bytes.
std::vector<uint8_t> readLinkKeyFile(const std::string& path);

/// Writes a new random 32-byte key to path (mode 0600, refused if path exists).
void writeNewLinkKeyFile(const std::string& path);

/// True when the host part of a tcp://HOST:PORT address is a loopback address (127.0.0.0/8,
/// ::1 or "localhost"), so that only this machine can reach it.
bool isLoopbackHost(const std::string& host);

}  // namespace apprentice
