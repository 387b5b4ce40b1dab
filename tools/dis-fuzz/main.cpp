// dis-fuzz: the standalone (AFL-style) driver of the DIS decoder's fuzz body
// (net/dis/fuzz.hpp), built with the normal toolchain.
//   dis-fuzz FILE...                 run each file as one datagram (AFL: dis-fuzz @@)
//   dis-fuzz                         one datagram from stdin
//   dis-fuzz --mutate N SEED FILE... N seeded random mutations of the files (bit flips, byte
//                                    sets, truncation, extension, length-field edits)
// Exit 0 when every invariant held; 1 (and the failing input as hex) otherwise. The libFuzzer
// build of the same body is `make fuzz-dis` (clang).
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <iterator>
#include <string>
#include <vector>

#include "app/cli.hpp"
#include "net/dis/fuzz.hpp"

namespace {
using Bytes = std::vector<uint8_t>;

bool run(const Bytes& b, keel::net::dis::FuzzCounts& c) {
  const char* what = "";
  if (keel::net::dis::fuzz_one(b, c, &what)) return true;
  std::cerr << "dis-fuzz: invariant broken: " << what << "\ninput:";
  for (uint8_t x : b) std::fprintf(stderr, " %02x", x);
  std::cerr << '\n';
  return false;
}

}  // namespace

int main(int argc, char** argv) {
  if (const int rc = keel::app::simple_help_version(
          argc, argv, "dis-fuzz",
          "dis-fuzz FILE...                  run each file as one DIS datagram (AFL: dis-fuzz @@)\n"
          "dis-fuzz                          one datagram from stdin\n"
          "dis-fuzz --mutate N SEED FILE...  N seeded random mutations of the files\n"
          "  Exit 0 when every decoder invariant held; 1 (and the failing input as hex) otherwise.");
      rc >= 0) {
    return rc;
  }
  keel::net::dis::FuzzCounts c;
  std::vector<Bytes> inputs;
  long mutations = 0;
  unsigned long long seed = 1;
  int i = 1;
  if (argc > 3 && std::string(argv[1]) == "--mutate") {
    mutations = std::atol(argv[2]);
    seed = std::strtoull(argv[3], nullptr, 10);
    i = 4;
  }
  for (; i < argc; ++i) {
    std::ifstream f(argv[i], std::ios::binary);
    if (!f) {
      std::cerr << "dis-fuzz: cannot read " << argv[i] << '\n';
      return 2;
    }
    inputs.emplace_back(std::istreambuf_iterator<char>(f), std::istreambuf_iterator<char>());
  }
  if (inputs.empty()) inputs.emplace_back(std::istreambuf_iterator<char>(std::cin), std::istreambuf_iterator<char>());
  for (const Bytes& b : inputs) {
    if (!run(b, c)) return 1;
  }
  uint64_t rng = seed;
  for (long m = 0; m < mutations; ++m) {
    if (!run(keel::net::dis::mutate_datagram(inputs[static_cast<size_t>(m) % inputs.size()], rng), c)) return 1;
  }
  std::printf("dis-fuzz: %llu PDUs: %llu decoded, %llu refused, %llu unsupported\n",
              static_cast<unsigned long long>(c.pdus), static_cast<unsigned long long>(c.ok),
              static_cast<unsigned long long>(c.refused), static_cast<unsigned long long>(c.unsupported));
  return 0;
}
