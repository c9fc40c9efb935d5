// libFuzzer target: Expression::Compile + evaluation (plugin/attack/expression.h). See fuzz_inputs.h.
#include "fuzz_inputs.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  accattack::fuzz::RunExpressionInput(data, size);
  return 0;
}
