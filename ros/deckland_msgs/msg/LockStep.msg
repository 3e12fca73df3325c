# Software in the loop: the simulator announces, before each /clock tick, how many input
# messages it has published in all (header.stamp = the tick). deckland_node with ~lockstep
# waits at that tick until it has received as many, so that no cycle runs before its inputs.
std_msgs/Header header
int64 messages_sent
