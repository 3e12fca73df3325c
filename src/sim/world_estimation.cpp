/// @file
/// The world's boat and visual measurements into the on-board pilot, each once it has
/// arrived on the UAV's computer (the link's and the detectors' delay queues).
#include "world_impl.hpp"

namespace deckland::sim {

void World::Impl::feed_pilot(double t_now) {
  while (const auto m = gnss_q.pop(t_now)) pilot->add(*m);
  while (const auto m = imu_q.pop(t_now)) pilot->add(*m);
  while (const auto m = tag_q.pop(t_now)) pilot->add(*m);
  while (const auto m = uvdar_q.pop(t_now)) pilot->add(*m);
}

}  // namespace deckland::sim
