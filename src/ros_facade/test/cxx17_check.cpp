// Compiled as C++17 with deckland's warnings (CMakeLists.txt): the facade header must stay
// clean C++17 that includes nothing of deckland's C++20 headers.
#if __cplusplus > 201703L
#error "this translation unit must be compiled as C++17"
#endif
#include "deckland/ros_facade/facade.hpp"

namespace {
[[maybe_unused]] deckland::ros_facade::Config default_config() {
  return deckland::ros_facade::Config{};
}
}  // namespace
