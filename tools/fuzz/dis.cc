// libFuzzer target: the DIS decoder's fuzz body (net/dis/fuzz.hpp: decode, re-encode, compare,
// the entity table), one datagram per input. Built by mk/fuzz.mk (make fuzz).
#include <cstddef>
#include <cstdint>

#include "net/dis/fuzz.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  keel::net::dis::FuzzCounts c;
  const char* what = "";
  if (!keel::net::dis::fuzz_one({data, size}, c, &what)) __builtin_trap();
  return 0;
}
