// libFuzzer target: LoadAttacks (plugin/io/attack_loader.h). See fuzz_inputs.h.
#include "fuzz_inputs.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  accattack::fuzz::RunAttacksInput(data, size);
  return 0;
}
