// libFuzzer target: LoadExperiment (plugin/io/experiment.h). See fuzz_inputs.h.
#include "fuzz_inputs.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  accattack::fuzz::RunExperimentInput(data, size);
  return 0;
}
