// libFuzzer target: ROS-shaped messages through the facade's on-board stack and conversions
// (ros_facade::Stack, src/ros_facade/convert.hpp). The input format and what counts as a
// finding: fuzz_entries.hpp and ros_messages_entry.cpp.
#include <cstddef>
#include <cstdint>

#include "fuzz_entries.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return deckland::fuzz::run_guarded(&deckland::fuzz::ros_messages, data, size);
}
