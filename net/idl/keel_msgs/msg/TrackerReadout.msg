# One tracker (kernel::sensors::TrackerReadout).
# Matches keel_msgs::msg::dds_::TrackerReadout_ (net/idl/sensor_readout.idl).
uint8 number  # 0: unused row
uint8 sources  # bit 1 periscope, bit 2 sonar
uint8 held  # 1 while the sonar holds the contact
uint8 reserved
uint32 observations
int64 last_t_ns
float64 bearing_deg  # the last observation's true bearing
float64 signal_excess_db  # the sonar's last figure
