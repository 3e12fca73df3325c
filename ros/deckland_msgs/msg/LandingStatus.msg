# The on-board stack after one cycle (published every cycle, stamped with the cycle's time).
# The *_id fields are the library's enum values (mission::State, mission::Reason,
# planner::PlanStatus, mpc::MpcStatus) beside their names.
std_msgs/Header header
string method            # mpc-faa, mpc-nofaa or mpc-ne
string cycle_status      # ok, no_odometry, invalid_time, time_went_backwards
string state             # mission state (Fig. 3): idle, get_altitude, ..., landed, aborted
uint8 state_id
string phase             # none, navigation, follow, landing
bool landing_requested
bool transitioned        # the transition_* fields describe this cycle's transition
string transition_from
string transition_to
string transition_reason
time transition_stamp
uint8 transition_from_id
uint8 transition_to_id
uint8 transition_reason_id
bool deck_prediction_valid
bool touchdown
time touchdown_stamp
int32 aborted_landings
bool new_plan
string plan_status       # planned, fallback, not_due, not_planning, no_prediction, ...
string mpc_status
uint8 plan_status_id
uint8 mpc_status_id
int32 qp_iterations
float64 solve_us         # wall time of this cycle's solve, NaN without a new plan
float64 cycle_us         # wall time of the whole cycle (queues, estimator, mission, planner)
float64 d_to_deck_m      # the plan's feet height above the predicted deck
int64 plans
int64 plan_fallbacks
# Every message the node received, and each verdict's count (names[i] has counts[i]).
int64 messages_received
string[] verdict_names
int64[] verdict_counts
# With a new plan: for each message received since the previous plan, the wall time from its
# arrival to this plan's publication [us].
float64[] input_latency_us
