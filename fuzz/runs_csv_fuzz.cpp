// libFuzzer target: the runs.csv reader (app::read_runs_csv), report and merge.
// The input format and what counts as a finding: fuzz_entries.hpp.
#include <cstddef>
#include <cstdint>

#include "fuzz_entries.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return deckland::fuzz::run_guarded(&deckland::fuzz::runs_csv, data, size);
}
