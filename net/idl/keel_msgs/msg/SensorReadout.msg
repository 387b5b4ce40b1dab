# The sensors in the master state (kernel::sensors::SensorReadout): periscope, last mark, trackers, solution.
# Matches keel_msgs::msg::dds_::SensorReadout_ (net/idl/sensor_readout.idl).
uint8 periscope_present
uint8 mast  # 0 lowered, 1 raising, 2 raised, 3 lowering
uint8 zoom  # 0 low (1.5x), 1 high (6x)
uint8 last_refusal  # Sight of the last refused mark (DBC MsMark comment)
uint32 alarms  # 1 mast too fast, 2 head under
float64 mast_position  # 0 lowered .. 1 raised
float64 magnification
float64 fov_deg
float64 azimuth_rel_deg
float64 azimuth_true_deg
float64 elevation_deg
float64 head_above_sea_m
uint32 marks
uint32 mark_refusals
uint32 in_view  # visible contacts in the field
uint32 solutions_sent  # solutions sent to fire control
MarkReadout last_mark
TrackerReadout[8] trackers  # the most recently observed first
SolutionReadout solution
