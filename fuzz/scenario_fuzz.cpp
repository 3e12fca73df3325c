// libFuzzer target: the scenario loader with --set overrides (app::load_scenario).
// The input format and what counts as a finding: fuzz_entries.hpp.
#include <cstddef>
#include <cstdint>

#include "fuzz_entries.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return deckland::fuzz::run_guarded(&deckland::fuzz::scenario, data, size);
}
