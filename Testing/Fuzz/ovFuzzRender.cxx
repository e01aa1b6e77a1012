// SPDX-License-Identifier: BSD-3-Clause
// libFuzzer target over the whole kernel (see ovFuzzCase.h for what the bytes mean and what is
// checked). Built and run by Testing/Scripts/test-fuzz.sh (clang-14,
// -fsanitize=fuzzer,address,undefined); replay one input with `ovFuzzRender <file>`.
#include "ovFuzzCase.h"

#include <cstdio>
#include <cstdlib>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* input, std::size_t size)
{
  const std::string bad = ovfuzz::RunCase(input, size);
  if (!bad.empty())
  {
    std::fprintf(stderr, "ovFuzzRender: %s\n", bad.c_str());
    std::abort();
  }
  return 0;
}
