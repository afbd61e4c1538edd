# rt/ramp/status, as a ROS 2 user declares it (app/dds/idl/ramp_msgs.idl is the
# source; the interop test decodes ramp's samples with this text).
std_msgs/Header header
uint8 health
uint8 state_code
string state
string goal_rejection
bool goal_active
float64 goal_x_m
float64 goal_y_m
float64 x_m
float64 y_m
float64 yaw_rad
float64 left_mps
float64 right_mps
float64 lidar_stamp_s
float64 odom_stamp_s
uint64 cycles
uint64 overruns
string pipeline
ramp_msgs/StageTiming[] stages
ramp_msgs/Counter[] counters
diagnostic_msgs/KeyValue[] parameters
