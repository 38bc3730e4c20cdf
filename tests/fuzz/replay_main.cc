// The fuzz targets without libFuzzer (a compiler without -fsanitize=fuzzer, as the default
// g++ build): runs every file of the seed corpus through the target, then a fixed number of
// inputs mutated from them (bytes flipped, inserted, removed, runs copied, cut short, random
// tails), reproducibly from a seed. Not coverage-guided: a regression run of the corpus and
// its neighbourhood, which the real fuzzing (scripts/fuzz.sh, clang) extends.
//
//   fuzz_<target> CORPUS_DIR [--mutations N] [--seed S]
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <random>
#include <string>
#include <vector>

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size);

namespace {

std::vector<uint8_t> mutate(const std::vector<uint8_t>& in, std::mt19937_64& rng) {
  std::vector<uint8_t> b = in;
  auto pick = [&](size_t n) { return n == 0 ? size_t{0} : static_cast<size_t>(rng() % n); };
  const int edits = 1 + static_cast<int>(rng() % 8);
  for (int e = 0; e < edits; ++e) {
    switch (rng() % 7) {
      case 0:  // flip a bit
        if (!b.empty()) b[pick(b.size())] ^= static_cast<uint8_t>(1u << (rng() % 8));
        break;
      case 1:  // set a byte to an interesting value
        if (!b.empty()) {
          static const uint8_t kValues[] = {0x00, 0x01, 0x7f, 0x80, 0xfe, 0xff};
          b[pick(b.size())] = kValues[rng() % sizeof(kValues)];
        }
        break;
      case 2:  // insert a random byte
        b.insert(b.begin() + static_cast<long>(pick(b.size() + 1)), static_cast<uint8_t>(rng()));
        break;
      case 3:  // remove a byte
        if (!b.empty()) b.erase(b.begin() + static_cast<long>(pick(b.size())));
        break;
      case 4:  // copy a run elsewhere
        if (b.size() > 2) {
          const size_t from = pick(b.size()), len = 1 + pick(std::min<size_t>(16, b.size() - from));
          const std::vector<uint8_t> run(b.begin() + static_cast<long>(from), b.begin() + static_cast<long>(from + len));
          b.insert(b.begin() + static_cast<long>(pick(b.size() + 1)), run.begin(), run.end());
        }
        break;
      case 5:  // cut short
        b.resize(pick(b.size() + 1));
        break;
      default:  // random tail
        for (size_t n = 1 + pick(16); n > 0; --n) b.push_back(static_cast<uint8_t>(rng()));
    }
  }
  return b;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: %s CORPUS_DIR [--mutations N] [--seed S]\n", argv[0]);
    return 2;
  }
  long mutations = 20000;
  uint64_t seed = 1;
  for (int i = 2; i + 1 < argc; i += 2) {
    if (std::strcmp(argv[i], "--mutations") == 0) mutations = std::atol(argv[i + 1]);
    else if (std::strcmp(argv[i], "--seed") == 0) seed = std::strtoull(argv[i + 1], nullptr, 10);
    else {
      std::fprintf(stderr, "%s: unknown option %s\n", argv[0], argv[i]);
      return 2;
    }
  }
  std::vector<std::vector<uint8_t>> corpus;
  std::error_code ec;
  for (const auto& e : std::filesystem::directory_iterator(argv[1], ec)) {
    if (!e.is_regular_file()) continue;
    std::ifstream f(e.path(), std::ios::binary);
    corpus.emplace_back(std::istreambuf_iterator<char>(f), std::istreambuf_iterator<char>());
  }
  if (ec || corpus.empty()) {
    std::fprintf(stderr, "%s: no seed inputs in %s\n", argv[0], argv[1]);
    return 2;
  }
  for (const auto& c : corpus) LLVMFuzzerTestOneInput(c.data(), c.size());
  std::mt19937_64 rng(seed);
  for (long i = 0; i < mutations; ++i) {
    const std::vector<uint8_t> m = mutate(corpus[rng() % corpus.size()], rng);
    LLVMFuzzerTestOneInput(m.data(), m.size());
  }
  std::printf("%zu seed inputs and %ld mutations, no failure\n", corpus.size(), mutations);
  return 0;
}
