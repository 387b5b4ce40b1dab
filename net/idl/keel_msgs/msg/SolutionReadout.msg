# The target motion analysis solution of the shown tracker (kernel::sensors::SolutionReadout).
# Matches keel_msgs::msg::dds_::SolutionReadout_ (net/idl/sensor_readout.idl).
uint8 valid
uint8 converged  # range sigma < a quarter of the range: good enough for fire control
uint8 tracker
uint8 reserved
uint32 observations
int64 t_ns
float64 range_m
float64 range_sigma_m
float64 bearing_deg
float64 course_deg
float64 course_sigma_deg
float64 speed_kn
float64 speed_sigma_kn
