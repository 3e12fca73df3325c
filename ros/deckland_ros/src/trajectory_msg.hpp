#pragma once
/// @file
/// The trajectory type deckland_node publishes on ~trajectory: the real
/// mrs_msgs/TrajectoryReference when mrs_msgs was found at build time, deckland_msgs' copy of
/// it (field for field) otherwise.

#ifdef DECKLAND_HAVE_MRS_MSGS
#include <mrs_msgs/TrajectoryReference.h>
#else
#include "deckland_msgs/TrajectoryReference.h"
#endif

namespace deckland_ros {
#ifdef DECKLAND_HAVE_MRS_MSGS
using TrajectoryMsg = mrs_msgs::TrajectoryReference;
#else
using TrajectoryMsg = deckland_msgs::TrajectoryReference;
#endif
}  // namespace deckland_ros
